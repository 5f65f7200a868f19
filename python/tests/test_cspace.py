"""The C-space grids as NumPy arrays: the plane and a joint pair."""

import numpy as np
import pytest

import hppm


def test_plane_grids_and_zero_set():
    s = hppm.Scenario.builtin("case2")
    c = hppm.cspace_plane(s, size=96)
    assert c.is_plane
    assert c.mask.shape == (96, 96) and c.mask.dtype == np.bool_
    assert c.field.shape == (96, 96) and c.field.dtype == np.float32
    assert c.g.shape == (96, 96)
    assert c.x.shape == (96,) and c.y.shape == (96,) 
    assert np.allclose(c.extent, (c.x[0], c.x[-1], c.y[0], c.y[-1]), rtol=1e-15)
    assert c.mask.any() and not c.mask.all()
    assert c.zero_set and all(z.ndim == 2 and z.shape[1] == 2 for z in c.zero_set)
    # The tracked path runs in the plane from (s, lambda) = (0, 0) to (0, 1) and crosses lambda = 1 three times.
    pts = np.vstack(c.path)
    assert np.allclose(pts[0], [0, 0], atol=1e-9) and np.allclose(pts[-1], [0, 1], atol=1e-6)
    assert c.crossings.shape == (3, 2)
    # g changes sign across the zero set: it has both signs in the window.
    assert (c.g > 0).any() and (c.g < 0).any()


def test_joint_pair_mask_agrees_with_the_verifier():
    s = hppm.Scenario.builtin("two-link")
    c = hppm.cspace_joints(s, 0, 1, size=(41, 33))
    assert c.mask.shape == (33, 41) and c.g is None
    rng = np.random.default_rng(3)
    for _ in range(60):
        k, l = rng.integers(33), rng.integers(41)
        pose = np.array([[c.x[l], c.y[k]]])
        collides = not hppm.verify(s, pose).collision_free
        assert collides == bool(c.mask[k, l]), (k, l)
    # On a two-link arm the slice is the whole C-space: the path starts at the start pose.
    assert np.allclose(c.path[0][0], s.start)
    by_name = hppm.cspace_joints(s, s.links[0].name, s.links[1].name, size=(41, 33))
    assert np.array_equal(by_name.mask, c.mask)


def test_bad_requests_name_the_argument():
    s = hppm.Scenario.builtin("case1")
    with pytest.raises(ValueError, match="joints: the two angles must differ"):
        hppm.cspace_joints(s, 1, 1)
    with pytest.raises(ValueError, match="^i: "):
        hppm.cspace_joints(s, 7, 1)
    with pytest.raises(ValueError, match="^size: "):
        hppm.cspace_plane(s, size=1)
    with pytest.raises(ValueError, match="^range: "):
        hppm.cspace_plane(s, window=(1, 0, 0, 1))
    with pytest.raises(ValueError, match="^segment: "):
        hppm.cspace_plane(s, segment=3)
