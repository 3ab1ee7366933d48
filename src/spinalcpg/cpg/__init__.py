"""The spinal CPG: configuration, gaits, coupled oscillators, the pattern read-out, the network.

=============== ==========================================================
module          what
=============== ==========================================================
``config``      :class:`SpinalCPGConfig`: every parameter, unit, range
``gaits``       gaits as data (walk, trot, pace, bound, pronk, gallop)
``oscillators`` coupled phase oscillators (pure functions, batched)
``patterns``    phases -> joint / tendon commands, steering: the linear maps
``waveforms``   evaluating a step in place, for 1 robot or thousands
``drive``       :class:`Drive` (descending input) and :class:`Feedback` (sensory input)
``network``     :class:`BatchedSpinalCPG`, :class:`SpinalCPG`
``io``          cpg_config.json: ours and the reference project's format
=============== ==========================================================
"""

from spinalcpg.cpg.config import SpinalCPGConfig
from spinalcpg.cpg.gaits import GAITS, gait_offsets
from spinalcpg.cpg.io import load_cpg_config, save_cpg_config
from spinalcpg.cpg.network import AMP_SCALE_RANGE, FREQ_SCALE_RANGE, BatchedSpinalCPG, SpinalCPG

__all__ = ["AMP_SCALE_RANGE", "FREQ_SCALE_RANGE", "GAITS", "BatchedSpinalCPG", "SpinalCPG", "SpinalCPGConfig",
           "gait_offsets", "load_cpg_config", "save_cpg_config"]
