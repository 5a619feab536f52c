"""The add-on's library loader (no Blender needed): loads the build, explains failures."""
import importlib.util
import os
import sys
import unittest

ADDON = os.path.join(os.path.dirname(__file__), "..", "..", "addon", "native_library.py")


def load_module():
    spec = importlib.util.spec_from_file_location("ridges_native_library", ADDON)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class LoaderTest(unittest.TestCase):
    def test_loads_the_built_library(self):
        lib = load_module().load()
        self.assertEqual(lib.ridges_abi_version(), load_module().ABI_VERSION)

    def test_missing_library_is_a_clear_error(self):
        old = os.environ.get("RIDGES_LIBRARY")
        os.environ["RIDGES_LIBRARY"] = "/nonexistent/libridges.so"
        try:
            module = load_module()
            paths = list(module.candidate_paths())
            self.assertEqual(paths[0], "/nonexistent/libridges.so")
            # Only the missing one: the error says where it looked and why.
            module.candidate_paths = lambda: iter(paths[:1])
            with self.assertRaises(module.LibraryError) as ctx:
                module.load()
            self.assertIn("/nonexistent/libridges.so: not found", str(ctx.exception))
        finally:
            if old is None:
                del os.environ["RIDGES_LIBRARY"]
            else:
                os.environ["RIDGES_LIBRARY"] = old

    def test_a_checkout_finds_its_build(self):
        module = load_module()
        build = os.path.realpath(os.path.join(os.path.dirname(ADDON), "..", "build", "lib",
                                              "libridges.so"))
        if os.path.isfile(build):
            self.assertIn(build, [os.path.realpath(p) for p in module.candidate_paths()])

    def test_manifest_is_valid_for_blender_extensions(self):
        import tomllib
        path = os.path.join(os.path.dirname(__file__), "..", "..", "blender_manifest.toml")
        with open(path, "rb") as f:
            m = tomllib.load(f)
        for key in ["schema_version", "id", "version", "name", "tagline", "maintainer", "type",
                    "blender_version_min", "license"]:
            self.assertIn(key, m)
        self.assertEqual(m["id"], "ridges")
        self.assertEqual(m["type"], "add-on")
        self.assertLessEqual(len(m["tagline"]), 64)
        self.assertFalse(m["tagline"].endswith("."))
        self.assertIn("linux-x64", m["platforms"])
        self.assertIn("files", m["permissions"])


if __name__ == "__main__":
    unittest.main()
