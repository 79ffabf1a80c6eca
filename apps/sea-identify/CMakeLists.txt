sea_add_tool(sea-identify DEPS ${sea_tool_deps_sea-identify})
