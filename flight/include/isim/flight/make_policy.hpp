// The scenario's policy, made from its `policy:` section.
#pragma once

#include <memory>

#include "isim/policy/policy.hpp"
#include "isim/scenarios/scenario.hpp"

namespace isim::flight {

using scenarios::Scenario;

// Creates the scenario's policy (throws InputError for bad parameters or files).
std::unique_ptr<policy::Policy> MakePolicy(const Scenario& s);

}  // namespace isim::flight
