#include "io/output.h"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <unistd.h>

#include "graspq/common/error.h"

namespace graspq::app {

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    GRASPQ_THROW_UNLESS(out.good(), "cannot open '", path, "' for writing");
    out << text;
    out.flush();
    if (!out.good()) {
      std::remove(tmp.c_str());
      GRASPQ_THROW_UNLESS(false, "cannot write '", path, "'");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    GRASPQ_THROW_UNLESS(false, "cannot move the output into place at '", path, "'");
  }
}

std::string ReadFileOrStdin(const std::string& path) {
  if (path == "-") {
    std::ostringstream buf;
    buf << std::cin.rdbuf();
    return buf.str();
  }
  std::ifstream in(path, std::ios::binary);
  GRASPQ_THROW_UNLESS(in.good(), "cannot open '", path, "' for reading");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  GRASPQ_THROW_UNLESS(!in.bad(), "error while reading '", path, "'");
  return text;
}

}  // namespace graspq::app
