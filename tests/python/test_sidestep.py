"""The Python module against the figures of the C++ tests (paper_like) and on bad input.

Run by ctest with the built module on PYTHONPATH: python3 -m unittest test_sidestep
"""
import json
import math
import os
import unittest

import numpy as np

import sidestep

# paper_like (host_sim/scenarios/paper_like.json, tests/paper_like_fixture.hpp).
START = [1.521, 0.227, 2.3258, 1.6777, -0.2054, 1.0823]
GOAL = [-0.4935, -0.2382, 1.9635, -1.6169, 0.3592, 1.3599]
DURATION = 15.0
CENTRE = [0.1957, 0.1401, 0.5738]
RADIUS = 0.0561


def paper_like_planner():
    planner = sidestep.Planner(sidestep.Robot.melfa_rv1a(), sidestep.Settings())
    planner.add_obstacle(sidestep.Obstacle.sphere(CENTRE, RADIUS))
    return planner


class PaperLike(unittest.TestCase):
    def test_plan_reproduces_the_cpp_figures(self):
        planner = paper_like_planner()
        self.assertEqual(planner.plan(START, GOAL, DURATION), sidestep.Status.ok)
        stats = planner.statistics
        self.assertAlmostEqual(stats.optimised_length, 0.581498, delta=1e-6)
        self.assertAlmostEqual(stats.predesigned_length, 0.532605, delta=1e-6)
        self.assertEqual(stats.windows, 1)
        self.assertGreaterEqual(stats.min_clearance, 0.1)
        self.assertGreaterEqual(stats.certified_clearance, 0.1)
        self.assertEqual(stats.optimiser, sidestep.OptimiserStatus.converged)
        self.assertTrue(planner.feasible())
        (window,) = planner.windows
        self.assertAlmostEqual(window["start"], 4.926, delta=1e-9)
        self.assertEqual(window["rho"].shape, (6,))

    def test_sampled_trajectory_is_the_plan(self):
        planner = paper_like_planner()
        planner.plan(START, GOAL, DURATION)
        tr = planner.sample_trajectory(samples=1501)
        self.assertEqual(tr["q"].shape, (1501, 6))
        self.assertEqual(tr["qdd"].shape, (1501, 6))
        self.assertEqual(tr["tip"].shape, (1501, 3))
        np.testing.assert_array_equal(tr["q"][0], START)
        np.testing.assert_array_equal(tr["q"][-1], GOAL)
        # The polyline through the tips on the planner's own grid is the optimised length.
        length = np.sum(np.linalg.norm(np.diff(tr["tip"], axis=0), axis=1))
        self.assertAlmostEqual(length, planner.statistics.optimised_length, delta=1e-9)
        clearance = np.linalg.norm(tr["tip"] - np.array(CENTRE), axis=1) - RADIUS
        self.assertGreaterEqual(clearance.min(), 0.1 - 1e-12)
        q, qd, qdd = planner.sample(7.5)
        np.testing.assert_array_equal(q, tr["q"][750])
        self.assertEqual(sidestep.Robot.melfa_rv1a().tip(q), list(tr["tip"][750]))
        self.assertTrue(np.all(np.isfinite(qd)) and np.all(np.isfinite(qdd)))

    def test_replan_after_a_detection(self):
        planner = sidestep.Planner(sidestep.Robot.melfa_rv1a())
        planner.plan(START, GOAL, DURATION)
        self.assertEqual(planner.windows, [])
        planner.add_obstacle(sidestep.Obstacle.sphere(CENTRE, RADIUS))
        self.assertEqual(planner.replan(2.0), sidestep.Status.ok)
        self.assertGreaterEqual(planner.windows[0]["start"], 2.0)
        self.assertTrue(planner.feasible())


class BadInput(unittest.TestCase):
    def assertStatus(self, status, call, *args, **kwargs):
        with self.assertRaises(sidestep.SidestepError) as caught:
            call(*args, **kwargs)
        self.assertEqual(caught.exception.status, status)
        self.assertIn(status.name, str(caught.exception))

    def test_invalid_robot_names_its_status(self):
        self.assertStatus(sidestep.Status.invalid_limits, sidestep.Robot.dh,
                          [{"a": 0.1, "lower": 1.0, "upper": -1.0}])
        self.assertStatus(sidestep.Status.invalid_joint_count, sidestep.Robot.dh, [])
        self.assertStatus(sidestep.Status.invalid_value, sidestep.Robot.dh, [{"d": math.nan}])
        with self.assertRaises(ValueError):
            sidestep.Robot.dh([{"alfa": 0.1}])  # a misspelt key is not silently zero

    def test_invalid_settings_obstacles_and_motion(self):
        settings = sidestep.Settings()
        settings.clearance = -0.1
        self.assertStatus(sidestep.Status.invalid_value, sidestep.Planner,
                          sidestep.Robot.melfa_rv1a(), settings)
        planner = sidestep.Planner(sidestep.Robot.melfa_rv1a())
        self.assertStatus(sidestep.Status.invalid_obstacle, planner.add_obstacle,
                          sidestep.Obstacle.sphere(CENTRE, -1.0))
        self.assertStatus(sidestep.Status.not_planned, planner.sample, 1.0)
        self.assertStatus(sidestep.Status.invalid_joint_count, planner.plan, START[:5], GOAL[:5],
                          DURATION)
        self.assertStatus(sidestep.Status.invalid_duration, planner.plan, START, GOAL, 0.0)
        outside = list(START)
        outside[0] = 3.0  # beyond 150 degrees
        self.assertEqual(planner.plan(outside, GOAL, DURATION, raise_on_failure=False),
                         sidestep.Status.start_outside_limits)
        self.assertStatus(sidestep.Status.start_outside_limits, planner.plan, outside, GOAL,
                          DURATION)
        # Inputs that would do nothing are refused, not ignored.
        self.assertStatus(sidestep.Status.invalid_value, planner.truncate_obstacles, -1)
        settings = sidestep.Settings()
        settings.link_clearance = 0.05  # without link_collisions
        self.assertStatus(sidestep.Status.invalid_value, sidestep.Planner,
                          sidestep.Robot.melfa_rv1a(), settings)
        planner.add_obstacle(sidestep.Obstacle.sphere(CENTRE, RADIUS))
        self.assertEqual(planner.plan(START, GOAL, DURATION), sidestep.Status.ok)
        with self.assertRaises(ValueError):
            planner.sample_trajectory(times=[0.0, 1.0], samples=11)
        self.assertEqual(len(planner.sample_trajectory(samples=11)["t"]), 11)
        self.assertEqual(len(planner.sample_trajectory(times=[0.0, 1.0])["t"]), 2)


class LimitsAndGoals(unittest.TestCase):
    def test_cartesian_goal(self):
        arm = sidestep.Robot.melfa_rv1a()
        # The paper_like goal as a tool point: the inverse kinematics reaches it (checked by FK).
        target = arm.tip(GOAL)
        q = arm.inverse_kinematics(target, START)
        np.testing.assert_allclose(arm.tip(q), target, atol=1e-6)
        self.assertTrue(np.all(q >= arm.lower) and np.all(q <= arm.upper))
        with self.assertRaises(sidestep.SidestepError) as caught:
            arm.inverse_kinematics([2.0, 0.0, 0.5], START)  # out of reach
        self.assertEqual(caught.exception.status, sidestep.Status.unreachable)

    def test_duration_from_the_limits(self):
        # No duration and no rate limit: nothing bounds T.
        with self.assertRaises(sidestep.SidestepError) as caught:
            paper_like_planner().plan(START, GOAL)
        self.assertEqual(caught.exception.status, sidestep.Status.invalid_duration)
        # The recorded scenario duration_chosen: the same choice as host_sim's (its description).
        here = os.path.dirname(os.path.abspath(__file__))
        with open(os.path.join(here, "..", "..", "host_sim", "scenarios", "duration_chosen.json")) as f:
            scenario = json.load(f)
        arm = sidestep.Robot.dh(scenario["robot"]["joints"], convention="modified")
        planner = sidestep.Planner(arm, sidestep.Settings())
        planner.add_obstacle(sidestep.Obstacle.sphere(CENTRE, RADIUS))
        self.assertEqual(planner.plan(START, GOAL), sidestep.Status.ok)
        choice = planner.duration_choice
        self.assertTrue(choice["chosen"])
        self.assertAlmostEqual(choice["without_avoidance"], 12.35475, delta=1e-5)
        self.assertAlmostEqual(choice["duration"], 18.158, delta=1e-3)
        self.assertAlmostEqual(planner.duration, choice["duration"], delta=0.0)
        # Without the bracket's halvings T is the first grown T that plans ok: T0 * 1.25^k.
        settings = sidestep.Settings()
        settings.duration_refine_steps = 0
        planner = sidestep.Planner(arm, settings)
        planner.add_obstacle(sidestep.Obstacle.sphere(CENTRE, RADIUS))
        self.assertEqual(planner.plan(START, GOAL), sidestep.Status.ok)
        coarse = planner.duration_choice
        growths = math.log(coarse["duration"] / coarse["without_avoidance"]) / math.log(1.25)
        self.assertAlmostEqual(growths, round(growths), delta=1e-9)
        self.assertGreater(coarse["duration"], choice["duration"])


class Presets(unittest.TestCase):
    def test_whole_arm(self):
        """link_only (tests/link_only_fixture.hpp): capsules on the UR5e's links keep clear."""
        radii = [0.06, 0.05, 0.045, 0.04, 0.035, 0.03]
        hp = math.pi / 2
        alpha = [hp, 0, 0, hp, -hp, 0]
        a = [0, -0.425, -0.3922, 0, 0, 0]
        d = [0.1625, 0, 0, 0.1333, 0.0997, 0.0996]
        rows = []
        for i in range(6):
            lim = math.pi if i == 2 else 2 * math.pi
            rows.append(dict(alpha=alpha[i], a=a[i], d=d[i], lower=-lim, upper=lim, link_radius=radii[i]))
        robot = sidestep.Robot.dh(rows, convention="standard")
        settings = sidestep.Settings()
        settings.link_collisions = True
        planner = sidestep.Planner(robot, settings)
        planner.add_obstacle(sidestep.Obstacle.sphere([-0.1795, 0.2652, 0.7359], 0.0499))
        start = [-1.4888, -0.5744, 1.4259, 1.8125, -0.2424, 1.5171]
        goal = [-0.3732, -1.3954, -1.5920, -1.3327, -1.3583, -0.0862]
        self.assertEqual(planner.plan(start, goal, 12.0), sidestep.Status.ok)
        self.assertGreaterEqual(planner.statistics.windows, 1)
        self.assertLess(planner.statistics.predesigned_min_clearance, 0.0)  # a link inside first
        self.assertGreaterEqual(planner.statistics.certified_clearance, 0.1)
        # Asked for, but no link has a radius: refused with its status.
        for r in rows:
            del r["link_radius"]
        with self.assertRaises(sidestep.SidestepError) as e:
            sidestep.Planner(sidestep.Robot.dh(rows, convention="standard"), settings)
        self.assertEqual(e.exception.status, sidestep.Status.no_link_capsules)

    def test_presets(self):
        self.assertEqual(sidestep.Robot.melfa_rv1a().joints, 6)
        self.assertEqual(sidestep.Robot.ur5e().joints, 6)
        self.assertEqual(sidestep.Robot.panda().joints, 7)
        # MELFA RV-1A at q = (0, 0, pi/2, 0, 0, 0): the tip at (0.232, 0, 0.640).
        tip = sidestep.Robot.melfa_rv1a().tip([0, 0, math.pi / 2, 0, 0, 0])
        np.testing.assert_allclose(tip, [0.232, 0.0, 0.640], atol=1e-12)
        self.assertEqual(sidestep.Status.invalid_limits.value, 6)
        # Every sidestep::Status, values 0 .. n-1 with the library's names.
        values = sorted(s.value for s in sidestep.Status.__members__.values())
        self.assertEqual(values, list(range(len(values))))
        self.assertGreaterEqual(len(values), 18)
        self.assertIn("unreachable", sidestep.Status.__members__)
        self.assertEqual(sidestep.Status.no_link_capsules.value, len(values) - 1)


if __name__ == "__main__":
    unittest.main()
