// `graspq object info MESH`: validity report, repairs, mass properties, ρ, bounding box of a mesh.
#include <iomanip>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "commands/object_options.h"
#include "graspq/common/error.h"
#include "graspq/objects/object_model.h"
#include "io/output.h"

namespace graspq::app {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json Mat(const Eigen::Matrix3d& m) {
  return {Vec(m.row(0).transpose()), Vec(m.row(1).transpose()), Vec(m.row(2).transpose())};
}

struct InfoArgs {
  std::string mesh;
  double scale = 1.0;
  double density = 1000.0;
  double mass = 0.0;
  bool no_repair = false;
  ObjectLoadArgs load;
  bool no_self_intersection_check = false;
  bool allow_self_intersections = false;
  OutputFormat format = OutputFormat::kJson;
  std::string out;
};

nlohmann::json ReportJson(const objects::MeshReport& r) {
  nlohmann::json repairs = nlohmann::json::array();
  for (const auto& x : r.repairs) repairs.push_back({{"kind", x.kind}, {"count", x.count}});
  return {{"input_vertices", r.input_vertices},
          {"input_polygons", r.input_polygons},
          {"vertices", r.vertices},
          {"triangles", r.triangles},
          {"components", r.components},
          {"closed", r.closed},
          {"manifold", r.manifold},
          {"oriented", r.oriented},
          {"outward", r.outward},
          {"boundary_edges", r.boundary_edges},
          {"non_manifold_edges", r.non_manifold_edges},
          {"non_manifold_vertices", r.non_manifold_vertices},
          {"degenerate_faces", r.degenerate_faces},
          {"self_intersection_checked", r.self_intersection_checked},
          {"self_intersecting_pairs", r.self_intersecting_pairs},
          {"repairs", repairs},
          {"warnings", r.warnings},
          {"problems", r.problems}};
}

std::string Table(const nlohmann::json& j) {
  std::ostringstream s;
  s << std::setprecision(6);
  auto v3 = [](const nlohmann::json& a) {
    std::ostringstream o;
    o << std::setprecision(6) << "[" << a[0].get<double>() << ", " << a[1].get<double>() << ", "
      << a[2].get<double>() << "]";
    return o.str();
  };
  const auto& r = j["report"];
  s << "mesh               " << j["mesh"].get<std::string>() << "\n"
    << "scale              " << j["conventions"]["scale"].get<double>() << " (file units -> m)\n"
    << "triangles          " << j["triangles"].get<std::size_t>() << "\n"
    << "vertices           " << j["vertices"].get<std::size_t>() << "\n"
    << "components         " << r["components"].get<std::size_t>() << "\n"
    << "closed/manifold    " << (r["closed"].get<bool>() ? "yes" : "no") << " / "
    << (r["manifold"].get<bool>() ? "yes" : "no") << "\n"
    << "outward oriented   " << (r["outward"].get<bool>() ? "yes" : "no") << "\n"
    << "self-intersections " << (r["self_intersection_checked"].get<bool>()
                                     ? std::to_string(r["self_intersecting_pairs"].get<std::size_t>())
                                     : std::string("not checked"))
    << "\n";
  s << "repairs            ";
  if (r["repairs"].empty()) s << "none";
  for (const auto& x : r["repairs"]) s << x["kind"].get<std::string>() << " x" << x["count"].get<std::size_t>() << "  ";
  s << "\n";
  const auto& rp = j["repair"];
  s << "repair mode        " << rp["mode"].get<std::string>() << "  (surface used: " << rp["surface"].get<std::string>()
    << ")\n";
  if (!rp["proxy"].is_null()) {
    const auto& p = rp["proxy"];
    s << "alpha-wrap proxy   alpha " << p["alpha"].get<double>() << " m, offset " << p["offset"].get<double>() << " m, "
      << p["triangles"].get<std::size_t>() << " triangles; Hausdorff input->proxy "
      << p["hausdorff_input_to_proxy"].get<double>() << " m, proxy->input " << p["hausdorff_proxy_to_input"].get<double>()
      << " m\n";
  }
  for (const auto& w : r["warnings"]) s << "warning            " << w.get<std::string>() << "\n";
  s << "volume             " << j["volume"].get<double>() << " m^3\n"
    << "surface area       " << j["surface_area"].get<double>() << " m^2\n"
    << "density            " << j["density"].get<double>() << " kg/m^3\n"
    << "mass               " << j["mass"].get<double>() << " kg\n"
    << "centre of mass     " << v3(j["center_of_mass"]) << " m\n"
    << "inertia (about Cm) " << v3(j["inertia"][0]) << "\n"
    << "                   " << v3(j["inertia"][1]) << "\n"
    << "                   " << v3(j["inertia"][2]) << " kg m^2\n"
    << "principal moments  " << v3(j["principal_moments"]) << " kg m^2\n"
    << "torque radius rho  " << j["torque_radius"].get<double>() << " m\n"
    << "bounding box       " << v3(j["bounding_box"]["min"]) << " .. " << v3(j["bounding_box"]["max"]) << " m\n";
  return s.str();
}

int RunInfo(const InfoArgs& a, const CommandContext& ctx) {
  ObjectLoadArgs load = a.load;
  if (a.no_repair) {
    GRASPQ_THROW_UNLESS(load.repair == "auto" || load.repair == "none", "--no-repair contradicts --repair ",
                        load.repair);
    load.repair = "none";
  }
  objects::LoadOptions options = ObjectLoadOptions(load, a.scale, nullptr);
  options.mass.density = a.density;
  options.mass.mass = a.mass;
  options.repair.check_self_intersections = !a.no_self_intersection_check;
  options.repair.allow_self_intersections = a.allow_self_intersections;
  const objects::ObjectModel obj = objects::LoadObject(a.mesh, options);
  const auto& m = obj.mass_properties();
  nlohmann::json j;
  j["command"] = "object info";
  j["mesh"] = a.mesh;
  j["conventions"] = {{"units", "SI: m, kg, kg*m^2"},
                      {"frame", "object frame O = file coordinates times scale"},
                      {"scale", obj.report().scale},
                      {"inertia", "about the centre of mass, axes of O"},
                      {"torque_radius", "max distance from the centre of mass to the surface"},
                      {"mass_from", a.mass > 0 ? "mass" : "density"}};
  j["report"] = ReportJson(obj.report());
  j["repair"] = ObjectRepairJson(obj);
  j["triangles"] = obj.triangle_count();
  j["vertices"] = obj.mesh().vertices.size();
  j["volume"] = m.volume;
  j["surface_area"] = obj.surface_area();
  j["density"] = m.density;
  j["mass"] = m.mass;
  j["center_of_mass"] = Vec(m.p_OCm);
  j["inertia"] = Mat(m.I_Cm_O);
  j["principal_moments"] = Vec(m.principal_moments);
  j["principal_axes"] = Mat(m.R_OP);
  j["torque_radius"] = obj.torque_radius();
  j["bounding_box"] = {{"min", Vec(obj.bounding_box().min())}, {"max", Vec(obj.bounding_box().max())}};
  const std::string text = a.format == OutputFormat::kTable ? Table(j) : j.dump(2) + "\n";
  if (!a.out.empty()) {
    WriteFileAtomically(a.out, text);
  } else {
    *ctx.out << text;
  }
  return 0;
}

}  // namespace

void RegisterObjectCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand("object", "Inspect object meshes");
  cmd->require_subcommand(1);
  auto* info = cmd->add_subcommand(
      "info", "Validity report, repairs, volume, centre of mass, inertia, torque radius, bounding box");
  auto args = std::make_shared<InfoArgs>();
  info->add_option("mesh", args->mesh, "Mesh file (.obj, .stl, .off, .ply)")->required();
  info->add_option("--scale", args->scale, "File units to metres (0.001 for a file in mm)");
  info->add_option("--density", args->density, "Density in kg/m^3 (default 1000)");
  info->add_option("--mass", args->mass, "Total mass in kg (overrides --density)");
  info->add_flag("--no-repair", args->no_repair, "Same as --repair none: only check; any defect is an error");
  AddObjectLoadOptions(*info, &args->load, "--size");
  info->add_flag("--no-self-intersection-check", args->no_self_intersection_check,
                 "Skip the self-intersection test");
  info->add_flag("--allow-self-intersections", args->allow_self_intersections,
                 "Accept self-intersecting meshes (with a warning)");
  info->add_option("--out", args->out, "Write the output to FILE (atomically) instead of stdout");
  AddFormatOption(*info, &args->format);
  info->callback([selected, args]() {
    *selected = [args](const CommandContext& ctx) { return RunInfo(*args, ctx); };
  });
}

}  // namespace graspq::app
