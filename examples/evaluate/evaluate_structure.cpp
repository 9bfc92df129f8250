// Reads a shell structure and its base mesh, evaluates the contact, gap and overlap errors
// exactly and prints them: voussoir as a library, through its installed CMake package.
//   evaluate_structure STRUCTURE.obj BASE_MESH.obj
#include <cstdio>
#include <exception>

#include "voussoir/voussoir.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s STRUCTURE.obj BASE_MESH.obj\n", argv[0]);
    return 2;
  }
  try {
    const voussoir::Structure structure = voussoir::read_structure(argv[1], argv[2]);
    const voussoir::Metrics m = voussoir::evaluate(structure);
    std::printf("%s", voussoir::metrics_table(m).c_str());
    std::printf("%zu elements; %s; Eq. 3 %s\n", structure.elements.size(),
                voussoir::errors_text(m.errors).c_str(), m.errors.eq3 ? "holds" : "fails");
    return m.errors.eq3 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evaluate_structure: %s\n", e.what());
    return 2;
  }
}
