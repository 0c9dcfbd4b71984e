"""The Python module against itself and the command line's guarantees: two exact backends
agree bit for bit on NumPy rays, occlusion agrees with hits, counters come back as a dict
(None for Embree), renders come back as arrays of the scene's shape, and bad input is a
ValueError that says what was wrong. Run by ctest with PYTHONPATH at build/python."""
import unittest

import numpy as np

import sphereflake


def random_rays(n, seed=2026):
    rng = np.random.default_rng(seed)
    origins = rng.normal(size=(n, 3))
    origins *= 3.0 / np.linalg.norm(origins, axis=1, keepdims=True)
    targets = rng.uniform(-1.5, 1.5, size=(n, 3))
    directions = targets - origins
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    return origins, directions


class ModuleTest(unittest.TestCase):
    def test_exact_backends_agree_bit_for_bit(self):
        origins, directions = random_rays(5000)
        wide = sphereflake.Backend("flake-wide", 5).intersect(origins, directions)
        user = sphereflake.Backend("embree-user", 5).intersect(origins, directions)
        self.assertGreater((wide["sphere"] >= 0).sum(), 1000)
        np.testing.assert_array_equal(wide["sphere"], user["sphere"])
        np.testing.assert_array_equal(wide["t"], user["t"])
        np.testing.assert_array_equal(wide["normal"], user["normal"])
        self.assertTrue(np.all(np.isinf(wide["t"][wide["sphere"] < 0])))

    def test_occlusion_is_a_hit_on_the_segment(self):
        origins, directions = random_rays(3000, seed=7)
        backend = sphereflake.Backend("bvh8:leaf=2", 4)
        hits = backend.intersect(origins, directions, threads=1)
        np.testing.assert_array_equal(backend.occluded(origins, directions),
                                      hits["sphere"] >= 0)
        short = np.full(len(origins), 0.5)  # segments that end before most hits
        blocked = backend.occluded(origins, directions, tfar=short)
        np.testing.assert_array_equal(blocked, hits["t"] <= 0.5)

    def test_counters_and_stats(self):
        origins, directions = random_rays(2000)
        counts = sphereflake.Backend("skiparray", 4).count(origins, directions)
        self.assertEqual(counts["rays"], 2000)
        self.assertGreater(counts["nodes"], 0)
        self.assertGreater(counts["bound_tests"], 0)
        self.assertIsNone(sphereflake.Backend("embree-spheres", 3).count(origins, directions))
        # embree-user's callbacks count their sphere tests; Embree's walk is not counted.
        user = sphereflake.Backend("embree-user", 4).count(origins, directions)
        self.assertGreater(user["sphere_tests"], 0)
        self.assertIsNone(user["nodes"])
        self.assertIsNone(user["bound_tests"])
        stats = sphereflake.Backend("flake-wide", 4).stats
        self.assertEqual(stats["spheres"], 820)
        self.assertEqual(stats["backend"], "flake-wide")

    def test_renders_have_the_scenes_shape(self):
        grey, stats = sphereflake.render(sphereflake.Backend("flake-wide", 3), width=24,
                                         height=16)
        self.assertEqual(grey.shape, (16, 24))
        self.assertGreater(stats["render_seconds"], 0)
        same, same_stats = sphereflake.render(sphereflake.Backend("skiparray", 3), width=24,
                                              height=16)
        np.testing.assert_array_equal(grey, same)
        colour, stats = sphereflake.render(sphereflake.Backend("flake-wide", 3, "balls"),
                                           "balls", width=24, height=16, spp=1)
        self.assertEqual(colour.shape, (16, 24, 3))
        self.assertEqual(stats["primary_rays"], 25 * 17)  # the pixel corners
        # Where the time went, with render --stats' keys: the eye rays' batches and the
        # renderer's own work took some.
        phases = stats["phase_thread_seconds"]
        self.assertEqual(list(phases), ["eye", "reflected", "shadow_from_spheres",
                                        "shadow_from_floor", "renderer"])
        self.assertGreater(phases["eye"], 0)
        self.assertGreater(phases["renderer"], 0)
        self.assertNotIn("phase_thread_seconds", same_stats)  # the 2005 tracer has none

    def test_bad_input_says_what_was_wrong(self):
        for args, words in ((("no-such", 3), "unknown backend"),
                            (("flake-wide", 12), "level 12 is taken by"),
                            (("bvh8:leaf=99", 3), "leaf"),
                            (("flake-wide", 3, "nope"), "scene 'nope'")):
            with self.assertRaises(ValueError) as caught:
                sphereflake.Backend(*args)
            self.assertIn(words, str(caught.exception))
        with self.assertRaises(ValueError):
            sphereflake.Backend("flake-wide", 3).intersect(np.zeros((4, 2)), np.zeros((4, 2)))


if __name__ == "__main__":
    unittest.main()
