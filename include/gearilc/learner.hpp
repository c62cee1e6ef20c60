#pragma once
// CF-ILC, header-only: window, low-pass, plateau DC removal, projections, the update,
// the trial supervisor and representative selection. Independent of the plant.

#include "gearilc/learner/dc_removal.hpp"
#include "gearilc/learner/lowpass.hpp"
#include "gearilc/learner/multichannel.hpp"
#include "gearilc/learner/options.hpp"
#include "gearilc/learner/projection.hpp"
#include "gearilc/learner/selection.hpp"
#include "gearilc/learner/supervisor.hpp"
#include "gearilc/learner/update.hpp"
#include "gearilc/learner/window.hpp"
