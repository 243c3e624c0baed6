#pragma once
// Where the shipped files are: models/ (the trained actor), scenarios/ (the
// paper's scenarios) and configs/ (training configurations). Found from the
// running executable, never from the machine it was built on:
// $AGV_DATA_DIR when set, else <prefix>/share/agv-tentacle for the <prefix>/bin
// that holds the executable (an installed `agv`, or the build tree, which
// mirrors an install).
#include <string>

namespace agv::files {

std::string data_dir();
// data_dir() + "/" + relative.
std::string data_path(const std::string& relative);

}  // namespace agv::files
