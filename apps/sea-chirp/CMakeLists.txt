sea_add_tool(sea-chirp DEPS ${sea_tool_deps_sea-chirp})
