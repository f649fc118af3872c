"""scenes.images (procedural textures) and scenes.lathe (the pin's surface of
revolution), checked against what they promise."""
import numpy as np

from scenes import images, lathe


def test_lattice_and_noise():
    v = images.lattice(np.arange(-50, 50), np.arange(100), seed=3)
    assert v.min() >= 0 and v.max() < 1 and len(np.unique(v)) == 100
    assert (v * 2 ** 32 == np.floor(v * 2 ** 32)).all()          # multiples of 2^-32
    x = np.arange(0, 5, 1 / 16)                                   # dyadic: exact + period
    a = images.value_noise(x, x / 2, 5, 3, seed=1)
    b = images.value_noise(x + 5, x / 2 + 3, 5, 3, seed=1)
    assert (a == b).all()                                         # periodic
    lat = images.value_noise(np.arange(5.0), np.zeros(5), 5, 3, seed=1)
    assert (lat == images.lattice(np.arange(5), np.zeros(5, int), 1)).all()  # passes the lattice


def test_wood_tiles_without_a_seam():
    w = images.wood().astype(int)
    assert w.shape == (512, 128, 3) and w.dtype == np.int64
    inner = np.abs(np.diff(w, axis=1)).max(axis=2)               # neighbour columns
    seam = np.abs(w[:, 0] - w[:, -1]).max(axis=1)                # last column -> first
    assert np.percentile(seam, 99) <= np.percentile(inner, 99.9)
    assert len(np.unique(w.reshape(-1, 3), axis=0)) > 500        # grain, not flat


def test_sphere_map_texels_are_the_opengl_sphere_map_of_their_directions():
    # OpenGL 1.1's GL_SPHERE_MAP: m = 2 sqrt(Rx^2 + Ry^2 + (Rz + 1)^2), s = Rx/m + 1/2
    size = 64
    u = (np.arange(size) + 0.5) / size
    U, V = np.meshgrid(u, u)
    x, y = 2 * U - 1, 2 * V - 1
    inside = x * x + y * y < 0.98
    nz = np.sqrt(np.where(inside, 1 - x * x - y * y, 0))
    R = np.stack([2 * nz * x, 2 * nz * y, 2 * nz * nz - 1], axis=-1)
    m = 2 * np.sqrt(R[..., 0] ** 2 + R[..., 1] ** 2 + (R[..., 2] + 1) ** 2)
    m = np.where(inside, m, 1.0)
    assert np.allclose((R[..., 0] / m + 0.5)[inside], U[inside])
    assert np.allclose((R[..., 1] / m + 0.5)[inside], V[inside])
    want = images.to_bytes(images.environment(R[..., 0], R[..., 1], R[..., 2]))
    assert (images.sphere_map(size)[inside] == want[inside]).all()
    env = images.sphere_map(256)
    assert env[200, 128, 2] > env[200, 128, 0]                  # sky above: blue
    assert env.shape == (256, 256, 3)


def test_decal_mask_and_colour():
    rgb, mask = images.pin_decal(256, 64)
    assert rgb.shape == (64, 256, 3) and mask.shape == (64, 256)
    assert set(np.unique(mask)) == {0, 255}
    assert mask[8].all() and mask[56].all()                       # the stripes go round
    front, back = mask[20:40, 48:80], mask[20:40, 176:208]
    assert front.any() and not back.any()                         # the crown faces s = 0.25


def test_pin_profile_and_normals():
    prof = lathe.bowling_pin(600)
    ys = np.array([p[0] for p in prof])
    rs = np.array([p[1] for p in prof])
    drs = np.array([p[2] for p in prof])
    assert ys[0] == 0 and ys[-1] == 15 and rs[-1] == 0
    assert 2.3 < rs.max() < 2.45 and abs(ys[rs.argmax()] - 4.5) < 0.5   # the belly
    # dr/dy is the derivative of the spline: compare with central differences
    # (below the tip's short last piece, whose third derivative is large)
    fd = (rs[2:] - rs[:-2]) / (ys[2:] - ys[:-2])
    body = ys[1:-1] < 14.8
    assert np.abs(fd - drs[1:-1])[body].max() < 0.01
    # the vertex normal (-cos a, -dr/dy, sin a) is perpendicular to both tangents
    for a in (0.0, 1.0, 2.5):
        for r, dr in zip(rs[::20], drs[::20]):
            n = np.array([-np.cos(a), -dr, np.sin(a)])
            along = np.array([-dr * np.cos(a), 1.0, dr * np.sin(a)])   # d/dy
            around = np.array([r * np.sin(a), 0.0, r * np.cos(a)])     # d/da
            assert abs(n @ along) < 1e-12 and abs(n @ around) < 1e-12
