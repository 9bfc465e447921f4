"""The simulated museum: floor plan, camera, range sensors, visitors, simulated robot, Gym env.

Modules: ``museum`` (plans, files, the default museum), ``camera`` (right-eye rendering and
ground truth), ``sensors`` (infrared, ultrasonic, laser), ``visitors`` (people, judgements,
teaching days), ``sim`` (``SimRobot``), ``gym_env`` (``BerensonMuseum-v0``), ``render``
(top-down map), ``geometry`` (vectorised rays). See ``docs/world.md``.
"""
