#pragma once
/// \file
/// Objects named on a command line or in a candidates / benchmark file: a mesh file (OBJ, STL, OFF, PLY)
/// or a generated object, in the vocabulary of `graspq plan --object`: sphere:R, box:XxYxZ,
/// cylinder:RxH, capsule:RxL (metres), mug, bottle, banana.

#include <string>
#include <vector>

#include "graspq/objects/object_model.h"

namespace graspq::experiments {

/// True if `spec` names a generated object (sphere:…, box:…, cylinder:…, capsule:…, mug, bottle, banana).
bool IsGeneratedObjectSpec(const std::string& spec);

/// Loads the object `spec` (a generated object, else a mesh file scaled by `scale` to metres).
/// Throws InputError naming `what` (e.g. "--objects") and the spec for bad sizes, unknown names or
/// unreadable / invalid meshes.
objects::ObjectModel LoadObjectSpec(const std::string& spec, double scale = 1.0, const std::string& what = "object");
/// Same with every loading option of a mesh file (scale, size, repair, mass); a generated object
/// ignores them (it is built valid, in metres).
objects::ObjectModel LoadObjectSpec(const std::string& spec, const objects::LoadOptions& options,
                                    const std::string& what = "object");

/// Expands an object list argument: a directory (its mesh files .obj .stl .off .ply, sorted by name) or a
/// comma-separated list of specs. Throws InputError if a directory holds no mesh file or the list is empty.
std::vector<std::string> ExpandObjectList(const std::string& dir_or_list, const std::string& what = "--objects");

/// A short label for an object spec: the file name without directory and extension, or the spec itself.
std::string ObjectLabel(const std::string& spec);

}  // namespace graspq::experiments
