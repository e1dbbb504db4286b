import os

import matplotlib

matplotlib.use("Agg")
os.environ.setdefault("COLUMNS", "200")

from hypothesis import settings  # noqa: E402

settings.register_profile("ci", max_examples=60, deadline=None)
settings.load_profile("ci")
