#include "gearilc/model/hybrid_system.hpp"

namespace gearilc {

const char* EventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::kContactLoss: return "contact_loss";
    case EventKind::kReengagement: return "reengagement";
    case EventKind::kFlankSwitch: return "flank_switch";
    case EventKind::kTensileRelease: return "tensile_release";
    case EventKind::kForceRecovery: return "force_recovery";
    case EventKind::kFloorEnter: return "floor_enter";
    case EventKind::kFloorExit: return "floor_exit";
    case EventKind::kStageSwitch: return "stage_switch";
  }
  return "unknown";
}

const char* SurfaceName(Surface s) {
  switch (s) {
    case Surface::kUpperGap: return "upper_gap";
    case Surface::kLowerGap: return "lower_gap";
    case Surface::kTrialForce: return "trial_force";
    case Surface::kFloor: return "stiffness_floor";
  }
  return "unknown";
}

std::vector<Witness> HybridSystem::Witnesses() const {
  std::vector<Witness> w;
  const int n = static_cast<int>(mesh_count());
  for (int m = 0; m < n; ++m)
    for (Surface s : kSurfaces)
      w.push_back({m, s, n == 1 ? std::string(SurfaceName(s)) : MeshName(m) + "." + SurfaceName(s)});
  return w;
}

EventKind KindOf(const Mode& from, const Mode& to, Flank last_flank, Surface surface) {
  if (surface == Surface::kFloor) return to.floored ? EventKind::kFloorEnter : EventKind::kFloorExit;
  if (surface == Surface::kTrialForce)
    return to.clipped ? EventKind::kTensileRelease : EventKind::kForceRecovery;
  if (from.flank != Flank::kNone && to.flank == Flank::kNone) return EventKind::kContactLoss;
  if (from.flank != Flank::kNone && to.flank != from.flank) return EventKind::kFlankSwitch;
  return to.flank == last_flank || last_flank == Flank::kNone ? EventKind::kReengagement
                                                              : EventKind::kFlankSwitch;
}

}  // namespace gearilc
