// Stand-in for the generated viewer page when viewer/node_modules is not installed: ViewerAvailable()
// is false and ViewerPage throws, saying what to run.
namespace graspq::scene::detail {
extern const char kViewerPageTemplate[];
extern const char kViewerThreeVersion[];
const char kViewerPageTemplate[] = "";
const char kViewerThreeVersion[] = "";
}  // namespace graspq::scene::detail
