#pragma once
// The options of learning with several channels (docs/model.md, "Several channels"): which
// actuator each channel drives and which mesh's DTE it learns from, how the channels are
// coordinated, and how the learner measures each mesh's DTE (the true deflection, or an
// estimate from quantised body encoders). Plain structs the config holds; the ranges are the
// key table's.

#include <cstdint>
#include <string>
#include <vector>

#include "gearilc/learner/multichannel.hpp"

namespace gearilc {

// one learning channel: an actuator (actuators[].name) and the mesh whose DTE it learns from
struct ChannelOptions {
  std::string actuator;
  std::string feedback_mesh;  // empty: the actuator's own mesh, or the learning mesh for a torque
};

struct ChannelsOptions {
  // empty: one channel, the first actuator, learning from the learning mesh (today's learner)
  std::vector<ChannelOptions> channels;
  learner::Coordination coordination = learner::Coordination::kParallel;
  // lambda of the joint gain and projection, relative to trace(H' H) / C (learner/multichannel.hpp)
  double joint_regularisation = 1e-3;
  // the frequency the gain matrix H is taken at: the in-phase part of the linear drivetrain's
  // response there (0: the static gain; for a line-of-action channel on its own mesh of a
  // serial train that is 1 / k_m, the paper's G_yu)
  double gain_frequency_Hz = 0.0;
};

// what the learner sees of each mesh: its DTE (the model's deflection x along the line of
// action), the DTE from encoders, or the deflection net of the mesh's transmission error,
// x - e (a force or strain measurement over k: what the mesh force follows where a mesh
// complies with its TE)
enum class DteSource { kTrue, kEncoders, kDeflection };

// an incremental encoder on every body: counts_per_rev counts per turn, the angle read as the
// middle of its count, white Gaussian angle noise of noise_rad before the count, and each
// encoder's zero at a phase drawn from the stream (seed, body)
struct EncoderOptions {
  long counts_per_rev = 4096;
  double noise_rad = 0.0;
  std::uint64_t seed = 1;
};

struct MeasurementOptions {
  DteSource dte = DteSource::kTrue;
  EncoderOptions encoders;
};

}  // namespace gearilc
