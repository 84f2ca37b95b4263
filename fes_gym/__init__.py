"""fes-gym: Gymnasium environments for FES/motor allocation in hybrid neuroprostheses.

Importing the package registers the environments under the ``fes_gym/`` namespace.
"""

from gymnasium.envs.registration import register, registry

__version__ = "0.1.0"

ENVIRONMENTS = {
    "fes_gym/KneeFES-v0": ("fes_gym.envs.knee:KneeFESEnv", "fes_gym.envs.knee_vector:KneeFESVectorEnv",
                           "Seated knee-extension rig, quadriceps FES only (seed 000 ch. 2-4)."),
    "fes_gym/KneeHybrid-v0": ("fes_gym.envs.knee:KneeHybridEnv", "fes_gym.envs.knee_vector:KneeHybridVectorEnv",
                              "Knee rig with quadriceps FES and a knee motor (seed 000 ch. 5-6)."),
    "fes_gym/Cycle-v0": ("fes_gym.envs.cycle:CycleEnv", "fes_gym.envs.cycle_vector:CycleVectorEnv",
                         "Motorized FES tricycle, coupled crank, 6 muscle groups and a motor (seed 001 ch. 2-4, 6)."),
    "fes_gym/SplitCrankCycle-v0": ("fes_gym.envs.cycle:SplitCrankCycleEnv",
                                   "fes_gym.envs.cycle_vector:SplitCrankCycleVectorEnv",
                                   "FES tricycle with split cranks, a motor and power meter per side (seed 001 ch. 5)."),
}

for _id, (_entry, _vector_entry, _) in ENVIRONMENTS.items():
    if _id not in registry:
        register(id=_id, entry_point=_entry, vector_entry_point=_vector_entry, disable_env_checker=False)
