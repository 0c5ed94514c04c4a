// The option registry (settings.h) as JSON, the form the add-on builds its
// panel from: {"options": [{"name", "type", "default", "min", "max", "unit",
// "quantity", "choices": [{"value", "label"}], "group", "label", "help"}]},
// max null when unbounded (min too, for a seed), in registry order.
#pragma once

#include <string>

namespace lightopt {

std::string optionsJson();

}  // namespace lightopt
