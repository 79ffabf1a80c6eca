sea_add_tool(sea-run DEPS sea::apps_common sea::apps_view sea::device sea::lti sea::plant sea::design sea::sim sea::link sea::io CLI11::CLI11)
