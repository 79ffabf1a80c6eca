sea_add_tool(sea-sim DEPS ${sea_tool_deps_sea-sim})
