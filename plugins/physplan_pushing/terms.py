"""The cost terms of a move and a push, measured in the physics log (the paper's eqs. 1–2, Akbari et al. 2015).

Push, per push action (eq. 1, generalised to unequal applications)::

    contact_power = Σ_k |F_k| · d_k / Δt_k        [N·m/s = J/s]   quantity object_power
    control_power = Σ_k |f_k| · d_k / Δt_k        [J/s]           quantity control_power

Move, per move action (eq. 2)::

    drive_effort  = Σ_i |f_i| · Δt_i · ρ_i        [N·m·s]         quantity drive_effort

The sums run over the *applications* of the action: maximal runs of equal
consecutive controls (:func:`physplan.models.merge_applications`), so a term
does not depend on how the planner cut the path. ``d_k`` is the displacement of
the pushed object and ``ρ_i`` the distance the robot covers; ``f`` is the
control force on the robot.

Which force is "the force applied by the robot" in eq. 1? ``contact_power``
reads it as the mean force the robot exerted **on the pushed object** during
application ``k`` (its contact impulse over the duration): what a push costs
physically, growing with the object's mass and friction. ``control_power``
is the literal reading, the planner's sampled control force, which does not
follow the object's mass; cost models price one or the other.
"""

from __future__ import annotations

from collections.abc import Sequence

from physplan.models import Application, merge_applications

__all__ = ["contact_force", "contact_power", "control_power", "drive_effort"]


def contact_force(application: Application, object_index: int) -> float:
    """|F| [N]: the mean force the robot exerted on object ``object_index`` during ``application``
    (its contact impulse [N·s] over the duration [s]).

    :raises ValueError: if the application records no contact impulses (a
        motion planner that does not pass the propagator's impulses on).
    """
    if not application.impulses:
        raise ValueError(
            "the push's applications record no contact impulses, so the force on the object is unknown; "
            "price it with the control force instead (cost model 'paper-control')"
        )
    return application.impulses[object_index] / application.duration


def contact_power(applications: Sequence[Application], object_index: int) -> float:
    """Σ_k |F_k| · d_k / Δt_k [J/s] over merged applications, ``F_k`` the force on object ``object_index``.

    :raises IndexError: if an application has no displacement or impulse at that index.
    :raises ValueError: if the applications record no contact impulses.
    """
    total = 0.0
    for app in merge_applications(applications):
        total += contact_force(app, object_index) * app.displacements[object_index] / app.duration
    return total


def control_power(applications: Sequence[Application], object_index: int) -> float:
    """Σ_k |f_k| · d_k / Δt_k [J/s] over merged applications, ``f_k`` the control force on the robot.

    :raises IndexError: if an application has no displacement at that index.
    """
    total = 0.0
    for app in merge_applications(applications):
        total += app.magnitude * app.displacements[object_index] / app.duration
    return total


def drive_effort(applications: Sequence[Application]) -> float:
    """Σ_i |f_i| · Δt_i · ρ_i [N·m·s] over merged applications."""
    total = 0.0
    for app in merge_applications(applications):
        total += app.magnitude * app.duration * app.robot_distance
    return total
