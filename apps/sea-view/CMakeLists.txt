sea_add_tool(sea-view DEPS sea::apps_common sea::apps_view CLI11::CLI11 Threads::Threads)
