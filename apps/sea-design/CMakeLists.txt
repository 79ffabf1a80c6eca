sea_add_tool(sea-design DEPS ${sea_tool_deps_sea-design})
