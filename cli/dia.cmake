# iVDL drawings and plan diagrams (cli/src/dia*.cpp, cli/src/draw.cpp):
# zlib and pugixml read and write Dia files, the Graphviz library lays out
# exported drawings and renders `instinct draw`. Debian: zlib1g-dev,
# libpugixml-dev, libgraphviz-dev (.ci/deps installs them).
find_package(ZLIB REQUIRED)
find_package(pugixml REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRAPHVIZ REQUIRED IMPORTED_TARGET libgvc libcgraph)
target_sources(instinct_host PRIVATE src/dia.cpp src/dia_export.cpp src/draw.cpp)
target_link_libraries(instinct_host PRIVATE ZLIB::ZLIB pugixml::pugixml PkgConfig::GRAPHVIZ)
