"""The host's side of the RenderMan built-ins: printf prints when the stream
is generated, the frame (pfman.environment) keys the stream cache, defaults
written in a space follow the frame, uniform random() is reproducible, a
uniform and a varying transform give the same bits."""
import numpy as np

import pfman
from pfman.environment import Environment
from pfman.runtime import Shader
from sim import Region

SRC = """
surface talk(float k = 2; point at = point "shader" (1, 2, 3);
             output varying float r = 0; output varying point moved = 0;
             output varying point moved_u = 0)
{
    printf("k=%f %s [%p] %d%%\\n", k, concat("a", "b"), at, 7);
    uniform float u = random();
    r = u;
    moved = transform("world", P * 0 + at);
    moved_u = transform("world", at);
    Ci = 0;
    Oi = 1;
}
"""
WORLD = (0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 3.0, -1.0, 0.5, 1.0)
SHADER = (2.0, 0, 0, 0, 0, 2.0, 0, 0, 0, 0, 2.0, 0, 0, 0, 1.0, 1)


def _shader():
    return Shader(pfman.compile_source(SRC, "talk.sl"))


def test_printf_prints_once_per_generation(capsys):
    sh = _shader()
    region = Region(2, 2)
    sh.run(region, {}, [], {"P": np.zeros((4, 3))})
    sh.run(region, {}, [], {"P": np.zeros((4, 3))})       # cached: nothing printed again
    assert capsys.readouterr().out == "k=2.000000 ab [1 2 3] 7%\n"
    sh.run(region, {"k": 0.5}, [], {"P": np.zeros((4, 3))})
    assert capsys.readouterr().out == "k=0.500000 ab [1 2 3] 7%\n"


def test_the_frame_keys_the_cache_and_moves_spaced_defaults(capsys):
    sh = _shader()
    region = Region(2, 2)
    P = np.zeros((4, 3))
    plain = sh.run(region, {}, [], {"P": P})
    frame = Environment.make(spaces={"world": WORLD, "shader": SHADER})
    framed = sh.run(region, {}, [], {"P": P}, env=frame)
    assert sh.generations == 2
    capsys.readouterr()
    # default `point "shader" (1, 2, 3)` in current space: (1, 2, 3) * SHADER = (2, 4, 7)
    assert np.array_equal(plain.outputs["moved"][0], [1, 2, 3])
    # transform("world", p) = p * inverse(WORLD): WORLD maps (x, y, z) to (-y + 3, x - 1, z + 0.5)
    x, y, z = 2.0, 4.0, 7.0
    want = np.array([y + 1, -(x - 3), z - 0.5])
    assert np.allclose(framed.outputs["moved"][0], want, atol=1e-6)
    # the host (uniform) and the array (varying) follow one recipe: the same bits
    assert np.array_equal(framed.outputs["moved"], framed.outputs["moved_u"])
    # a uniform random() is the same number after a regeneration (the frame's seed)
    again = Shader(sh.compiled).run(region, {}, [], {"P": P}, env=frame)
    capsys.readouterr()
    assert again.outputs["r"][0] == framed.outputs["r"][0] == plain.outputs["r"][0]
    other = sh.run(region, {}, [], {"P": P}, env=Environment.make(seed=7))
    capsys.readouterr()
    assert other.outputs["r"][0] != plain.outputs["r"][0]
