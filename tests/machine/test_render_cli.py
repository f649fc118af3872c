"""`pfman render`: a scene file to a PNG and a summary."""
import json

import numpy as np
from PIL import Image

from pfman.cli import main



def test_render_writes_png_and_summary(tmp_path, capsys):
    scene = tmp_path / "s.py"
    scene.write_text("\n".join([
        "from sim.gl import *",
        "glLoadExtensionCodeEXT('brick.pf')",
        "glLoadExtensionCodeEXT('ambientlight.pf')",
        "b = glNewShaderEXT('brick')",
        "glEndShaderEXT()",
        "glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)",
        "amb = glNewLightEXT('ambientlight')",
        "glEnable(amb)",
        "glShaderEXT(b)",
        "glBegin(GL_QUADS)",
        "for x, y in ((-1, -1), (1, -1), (1, 1), (-1, 1)):",
        "    glTexCoord2f((x + 1) / 2, (y + 1) / 2)",
        "    glVertex3f(x, y, 0)",
        "glEnd()"]))
    out, js = tmp_path / "o.png", tmp_path / "o.json"
    code = main(["render", str(scene), "-o", str(out), "--size", "40x20", "--samples", "4",
                 "--shading-nodes", "2", "--render-nodes", "2", "--workers", "0", "--quiet",
                 "--json", str(js)])
    assert code == 0
    text = capsys.readouterr().out
    assert "regions: 1 (1 with surfaces)" in text           # 80x40 samples: one region
    assert "cycles per region: min" in text and "frames/s" in text and "bytes/pixel" in text
    img = np.asarray(Image.open(out))
    assert img.shape == (20, 40, 3) and img.any()
    data = json.loads(js.read_text())
    assert data["regions"] == 1 and "timings" in data and data["shading_nodes"] == 2


def test_render_reports_scene_errors(tmp_path, capsys):
    scene = tmp_path / "bad.py"
    scene.write_text("from sim.gl import *\nglVertex3f(0, 0, 0)\n")
    assert main(["render", str(scene), "-o", str(tmp_path / "x.png"), "--workers", "0",
                 "--quiet", "--size", "8x8"]) == 1
    err = capsys.readouterr().err
    assert f"{scene}:2: error: GLError: glVertex3f" in err


def test_render_usage_errors(tmp_path, capsys):
    assert main(["render", str(tmp_path / "missing.py"), "-o", "x.png"]) == 2
    assert main(["render", str(tmp_path / "missing.py"), "-o", "x.png", "--size", "big"]) == 2
