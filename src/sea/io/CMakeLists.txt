sea_add_layer(io DEPS sea::lti sea::plant sea::identify sea::design nlohmann_json::nlohmann_json)
