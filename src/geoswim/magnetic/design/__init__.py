"""Design of magnetic swimmers (thesis Sec. 4.4.1 and 4.5).

* :mod:`.perturbation`: second-order asymptotics of the displacement per cycle under
  ``u = (1, eps sin(omega t))`` for any chain (Eq. 4.14-4.17, corrected);
* :mod:`.optimize`: magnetisation ratios of the three-link swimmer (asymptotic and brute
  force);
* :mod:`.decoupling`: ``J = P H^-1`` and its curl for the spring-free two-link swimmer
  (Eq. 4.19-4.22);
* :mod:`.inverse`: field inputs ``u = H^-1 theta_d'`` for desired orientation loops
  (Eq. 4.23-4.24) and their optimisation;
* :mod:`.plot`: the figures (4.7-4.9).
"""

from __future__ import annotations
