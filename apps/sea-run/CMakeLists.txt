sea_add_tool(sea-run DEPS ${sea_tool_deps_sea-run})
