// envmap-render: renders envmap scene files without Python. A thin main() over the library.
#include <CLI/CLI.hpp>

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"envmap-render: render an envmap scene file"};
  app.set_version_flag("--version", std::string("envmap-render ") + ENVMAP_VERSION);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
