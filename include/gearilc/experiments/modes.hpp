#pragma once
// The drivetrain linearised at each mesh's period-mean stiffness with contact closed, all
// bodies free: natural frequencies (rigid-body modes at 0 Hz), modal damping ratios, mode
// shapes and where each mode's strain energy sits (gearsim modes). The paper's pair is the
// drivetrain of its two inertias and one mesh.

#include <string>
#include <vector>

#include "gearilc/experiments/problem.hpp"
#include "gearilc/model/drivetrain.hpp"

namespace gearilc {

struct NaturalMode {
  double frequency_Hz = 0.0;
  // zeta = phi' C phi / (2 w phi' M phi) of the undamped shape (0 for a rigid-body mode)
  double damping_ratio = 0.0;
  std::vector<double> shape;  // per generalised coordinate (LinearDrivetrain::dof_names), max |.| = 1
  std::vector<std::pair<std::string, double>> strain_energy;  // per element, fractions summing to 1 (0 at 0 Hz)
  // a planetary structure (Lin and Parker 1999): "rotational" (the central members only rotate),
  // "translational" (they only translate), "planet" (they are at rest) or "mixed"; empty else
  std::string kind;
  int multiplicity = 1;  // modes of this frequency (within 1e-6 of it)
};


struct ModesResult {
  std::vector<std::string> dof_names;
  std::vector<NaturalMode> modes;  // ascending frequency
  // for the interference diagram: each mesh's name, the mesh frequency per task rpm
  // (Z_p x the pinion's speed ratio / 60) and the task's speed range
  struct MeshOrder {
    std::string name;
    double mesh_Hz_per_task_rpm = 0.0;
  };
  std::vector<MeshOrder> meshes;
  double task_min_rpm = 0.0, task_max_rpm = 0.0;
};

// the kind of each mode of a planetary structure, from its shape: the central members' share of
// the mode's kinetic energy (phi' M phi) in rotation and in translation, each against 1e-8;
// central: every body that is not a planet (a body whose bearing sits on a carrier)
void ClassifyPlanetaryModes(const DrivetrainParams& params, const LinearDrivetrain& linear, ModesResult* result);

// the modes of a linear drivetrain (frequencies below 1e-6 Hz are reported as 0)
ModesResult ComputeModes(const LinearDrivetrain& linear);
ModesResult RunModes(const TrialProblem& problem);

}  // namespace gearilc
