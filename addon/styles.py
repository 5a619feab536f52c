# SPDX-License-Identifier: GPL-3.0-or-later
"""How each ridge type looks, as in the paper's figures: max ridges blue, min ridges red,
hyperbolic ridges green (max) and yellow (min) as in its Fig. 6c, crests thicker; umbilics are
small green markers. Shared by the panel and the batch renderer."""

# Linear RGB.
COLOURS = {
    "max-crest": (0.02, 0.10, 0.80),
    "max-elliptic": (0.10, 0.35, 1.00),
    "max-hyperbolic": (0.02, 0.60, 0.15),
    "min-crest": (0.75, 0.02, 0.02),
    "min-elliptic": (1.00, 0.18, 0.10),
    "min-hyperbolic": (1.00, 0.80, 0.02),
    "umbilics": (0.25, 1.00, 0.05),
    "surface": (0.80, 0.80, 0.78),
}

# Curve radius relative to the thickness setting.
THICKNESS_FACTOR = {"crest": 1.6, "elliptic": 1.0, "hyperbolic": 1.0}

# Umbilic marker radius and default curve radius, as fractions of the domain diagonal.
UMBILIC_RADIUS = 0.006
DEFAULT_THICKNESS = 0.0015


def thickness_factor(ridge_type):
    return THICKNESS_FACTOR[ridge_type.split("-", 1)[1]]
