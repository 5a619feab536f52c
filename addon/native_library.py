# SPDX-License-Identifier: GPL-3.0-or-later
"""Finds and loads libridges.so with ctypes: RIDGES_LIBRARY, else the copy next to the add-on,
else (in a source checkout) build/lib. The zip's copy finds the libraries it needs in lib/ beside
it through its RUNPATH ($ORIGIN/lib, each of those has $ORIGIN): nothing to preload here."""
import ctypes
import os

LIBRARY_NAME = "libridges.so"
ABI_VERSION = 4


class LibraryError(RuntimeError):
    """The native library is missing, cannot be loaded, or has another ABI version."""


def candidate_paths():
    env = os.environ.get("RIDGES_LIBRARY")
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    yield os.path.join(here, LIBRARY_NAME)
    # A source checkout (addon/ beside build/), for running from the repository.
    checkout_build = os.path.join(os.path.dirname(here), "build", "lib", LIBRARY_NAME)
    if os.path.basename(here) == "addon" and os.path.isfile(checkout_build):
        yield checkout_build


def load():
    """Returns the loaded library, or raises LibraryError saying where it looked and why."""
    tried = []
    for path in candidate_paths():
        if not os.path.isfile(path):
            tried.append(f"{path}: not found")
            continue
        try:
            lib = ctypes.CDLL(path)
        except OSError as e:
            tried.append(f"{path}: {e}")
            continue
        lib.ridges_abi_version.restype = ctypes.c_int
        version = lib.ridges_abi_version()
        if version != ABI_VERSION:
            tried.append(f"{path}: ABI version {version}, this add-on needs {ABI_VERSION}")
            continue
        return lib
    raise LibraryError("cannot load the Ridges native library; " + "; ".join(tried))
