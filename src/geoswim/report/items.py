"""The report's items (each registers itself with :func:`geoswim.report.item`)."""

from __future__ import annotations

from . import items_ch3 as _items_ch3  # noqa: F401
from .core import MISSING

# Thesis items not reproduced yet (removed from this list as their items register).
for _name, _title in [
    ("fig3.2", "Fig. 3.2: minimum singular value of the controllability Lie algebra"),
    ("fig3.3", "Fig. 3.3: connection curvature functions of the 3D swimmer"),
    ("fig3.4", "Fig. 3.4: translation gait over the curvature functions"),
    ("fig3.6-3.8", "Figs. 3.6-3.8: rotation gaits"),
    ("fig3.9", "Fig. 3.9: translation from the averaged-body-frame initial attitude"),
    ("fig3.12", "Fig. 3.12: simulated side of the robot comparison"),
    ("fig4.2", "Fig. 4.2: frequency sweep of the two-link magnetic swimmer"),
    ("fig4.3", "Fig. 4.3: limit cycle from random initial orientations"),
    ("fig4.4", "Fig. 4.4: translation trajectory of the two-link swimmer"),
    ("fig4.5", "Fig. 4.5: rectangle by switching"),
    ("fig4.6", "Fig. 4.6: circle and turn in place"),
    ("tables4.2-4.5", "Tables 4.2-4.5: translation of two- and three-link swimmers"),
    ("fig4.7", "Fig. 4.7: perturbation theory against simulation"),
    ("opt3link", "Sec. 4.4.1: optimal magnetisation ratios of the three-link swimmer"),
    ("fig4.8", "Fig. 4.8: curl J of the two-link swimmer with the limit cycle"),
    ("fig4.9", "Fig. 4.9: inverse-designed field input"),
    ("fig4.13", "Fig. 4.13: single-link turning time against magnetisation"),
]:
    MISSING.setdefault(_name, (_title, "capability not built yet"))
