# Type stubs of gearsim.learner (the plant-independent CF-ILC of Algorithm 1).
from typing import List, Sequence, Tuple

import numpy as np
import numpy.typing as npt

class Options:
    trials: int
    q_f: float
    gamma0: float
    gamma_up: float
    gamma_max: float
    gamma_down: float
    window_start_s: float
    window_end_s: float
    window_ramp_s: float
    cutoff_Hz: float
    u_min_kN: float
    u_max_kN: float
    du_max_kN: float
    accept_loss_pp: float
    accept_reengagements: int
    accept_peak_ratio: float
    rollback: bool
    norollback_judge_last_safe: bool
    def __init__(self) -> None: ...

class Decision:
    trial: int
    gamma_used: float
    safe: bool
    retained: bool
    failed: List[str]
    gamma_next: float

# start, then propose and report in turn: out of order raises RuntimeError; y_um of another
# length than n, NaN or inf in it, or a NaN, inf or negative measure raises ValueError naming
# it, and changes nothing
class Supervisor:
    # ValueError: bad options, n == 0, fs not positive and finite, G_yu_kN_per_um not finite
    def __init__(self, options: Options, n: int, fs: float, G_yu_kN_per_um: float) -> None: ...
    def start(self, y_um: Sequence[float], contact_loss_pct: float, reengagements: int, peak_force_kN: float) -> None: ...
    def propose(self) -> npt.NDArray[np.float64]: ...  # RuntimeError before start
    # RuntimeError before start, or without a propose since the last report
    def report(self, y_um: Sequence[float], contact_loss_pct: float, reengagements: int,
               peak_force_kN: float) -> Decision: ...
    @property
    def gamma(self) -> float: ...
    @property
    def next_trial(self) -> int: ...

class MultiDecision:
    trial: int
    gamma_used: float
    safe: bool
    retained: bool
    failed: List[str]          # "<mesh>.<limit>", "<channel>.input_amplitude" / ".input_increment"
    meshes_failed: List[int]
    gamma_next: float

# several channels learning from several meshes (parallel or joint coordination); measures are
# one (contact_loss_pct, reengagements, peak_force_kN) per mesh; the calls go as Supervisor's
class MultiSupervisor:
    # H: meshes x channels, um of each mesh's DTE per unit of each channel's input; bounds:
    # (u_min, u_max, du_max) per channel in its unit; ValueError on bad options or shapes
    def __init__(self, options: Options, n: int, fs: float, H: Sequence[Sequence[float]],
                 bounds: Sequence[Tuple[float, float, float]], feedback_mesh: Sequence[int],
                 coordination: str = "parallel", regularisation: float = 1e-3,
                 mesh_names: Sequence[str] = ..., channel_names: Sequence[str] = ...) -> None: ...
    def start(self, y_um: Sequence[Sequence[float]], measures: Sequence[Tuple[float, int, float]]) -> None: ...
    def propose(self) -> List[npt.NDArray[np.float64]]: ...
    def report(self, y_um: Sequence[Sequence[float]], measures: Sequence[Tuple[float, int, float]]) -> MultiDecision: ...
    @property
    def G(self) -> List[List[float]]: ...  # channels x meshes, unit per um
    @property
    def gamma(self) -> float: ...
    @property
    def next_trial(self) -> int: ...

def box_projection(Q: Sequence[Sequence[float]], target: Sequence[float], lo: Sequence[float],
                   hi: Sequence[float]) -> List[float]: ...
def lowpass(x: Sequence[float], fs: float, cutoff_Hz: float) -> npt.NDArray[np.float64]: ...
def window(n: int, fs: float, start_s: float, end_s: float, ramp_s: float) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int32]]: ...
def project_amplitude(u: Sequence[float], u_min: float, u_max: float) -> npt.NDArray[np.float64]: ...
def project_increment(u: Sequence[float], dv: float) -> npt.NDArray[np.float64]: ...
