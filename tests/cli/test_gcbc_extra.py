"""torch is the optional extra ``skilldsl[gcbc]``: training gcbc without it is a clear input error."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# torch hidden as if it were not installed: a finder ahead of the others refuses it, so `import torch`
# raises ModuleNotFoundError(name="torch") and "torch" never enters sys.modules (scipy and scikit-learn
# look there to recognise tensors)
WITHOUT_TORCH = """
import sys
from importlib.abc import MetaPathFinder

class NoTorch(MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] == "torch":
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return None

sys.meta_path.insert(0, NoTorch())
from skilldsl.cli import main
sys.exit(main(sys.argv[1:]))
"""


def skilldsl_without_torch(*argv) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", WITHOUT_TORCH, *map(str, argv)], cwd=ROOT, capture_output=True,
                          text=True, timeout=300)


def test_training_gcbc_without_torch_exits_2_and_names_the_extra(skill_dir):
    result = skilldsl_without_torch("train", skill_dir, "--encoder", "gcbc")
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    assert "needs torch" in result.stderr and "pip install 'skilldsl[gcbc]'" in result.stderr
    assert not (skill_dir / "models" / "gcbc.npz").exists()


def test_other_encoders_train_without_torch(skill_dir):
    result = skilldsl_without_torch("train", skill_dir, "--encoder", "dmp")
    assert result.returncode == 0, result.stderr
    assert (skill_dir / "models" / "dmp.npz").is_file()
