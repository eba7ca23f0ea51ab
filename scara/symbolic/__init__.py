"""Symbolic derivation of the SCARA model (needs sympy; never imported by ``import scara``).

Modules, in the order of the derivation:

* :mod:`scara.symbolic.symbols`: the joint, velocity and parameter symbols;
* :mod:`scara.symbolic.kinematics`: DH table, forward kinematics, geometric and analytic Jacobians;
* :mod:`scara.symbolic.dynamics`: energies, Lagrangian, ``B``, ``C`` (Christoffel), ``g``;
* :mod:`scara.symbolic.regressor`: the Slotine--Li regressor and the base parameters;
* :mod:`scara.symbolic.report`: Appendix A of the report as printed, for the errata comparison;
* :mod:`scara.symbolic.codegen`: writes :mod:`scara._generated` (``python -m scara.symbolic.codegen``);
* :mod:`scara.symbolic.ccodegen`: writes the C99 model ``scara/c/scara_model.h`` and ``scara_model.c``
  from the same expressions (``python -m scara.symbolic.ccodegen``).
"""
