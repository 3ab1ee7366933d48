"""Evolving CPG configurations with CMA-ES (``spinalcpg evolve``).

=============== ==========================================================
module          what
=============== ==========================================================
``genome``      searched parameters, bounds, normalisation, decoding
``fitness``     rollouts on perturbed starts and their score
``backends``    serial, local processes, Ray
``search``      the CMA-ES loop, checkpoints, the output cpg_config.json
=============== ==========================================================
"""

from spinalcpg.evolution.fitness import TERRAIN_LAYOUTS, FitnessWeights
from spinalcpg.evolution.genome import Genome, make_genome, profile_dict
from spinalcpg.evolution.search import Budget, EvolutionSettings, RunState, evolve
from spinalcpg.parallel import make_backend

__all__ = ["TERRAIN_LAYOUTS", "Budget", "EvolutionSettings", "FitnessWeights", "Genome", "RunState", "evolve",
           "make_backend", "make_genome", "profile_dict"]
