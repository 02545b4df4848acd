"""``python -m gollum.envs.morf`` regenerates the checked-in ``assets/morf.xml``."""

from gollum.envs.morf.env import MODEL_PATH
from gollum.envs.morf.model import build_xml

MODEL_PATH.write_text(build_xml())
print(f"wrote {MODEL_PATH}")
