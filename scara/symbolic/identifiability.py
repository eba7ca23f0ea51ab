"""How each entry of the report's parameter vector ``pi`` can be identified from joint torques.

Read off the base parameters of :func:`scara.symbolic.regressor.base_parameters`: an entry is
identifiable individually when a base parameter equals it alone, only in combination when it appears
only in base parameters that combine several entries, and not at all when its column of ``Y`` is zero.
"""

__all__ = ["identifiability_classes"]


def identifiability_classes(base):
    """How each entry of the report's ``pi`` can be identified from joint torques.

    Parameters
    ----------
    base : dict
        The result of :func:`scara.symbolic.regressor.base_parameters` (keys ``beta``, the base
        parameters as sympy expressions in ``pi``, and ``unidentifiable``, the indices of the zero
        columns of ``Y``).

    Returns
    -------
    dict
        ``{j: (kind, ks)}`` for ``j = 0..19`` (index into ``pi``): ``kind`` is ``"individual"`` (a base
        parameter equals ``pi_j`` alone), ``"combination"`` (``pi_j`` appears only in base
        parameters that combine several entries of ``pi``) or ``"none"`` (its column of ``Y`` is
        zero); ``ks`` are the indices of the base parameters holding ``pi_j``.
    """
    from .regressor import PI

    classes = {}
    for j, p in enumerate(PI):
        ks = tuple(k for k, b in enumerate(base["beta"]) if p in b.free_symbols)
        if j in base["unidentifiable"]:
            kind = "none"
        elif any(base["beta"][k] == p for k in ks):
            kind = "individual"
        else:
            kind = "combination"
        classes[j] = (kind, ks)
    return classes
