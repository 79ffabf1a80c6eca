sea_add_tool(sea-sim DEPS sea::apps_common sea::sim sea::io CLI11::CLI11)
