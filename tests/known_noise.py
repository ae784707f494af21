"""Lines that libraries print on stderr by themselves, which the tests may drop (and only these)."""

import re

# pybullet's C library prints its build date when it is first imported, on file descriptor 2, e.g.
# "pybullet build time: Jan 29 2025 23:17:20"; nothing can turn it off short of redirecting the descriptor.
PYBULLET_BANNER = re.compile(r"^pybullet build time: [A-Z][a-z]{2} [ \d]\d \d{4} \d\d:\d\d:\d\d$")


def without_known_noise(text):
    """``text`` without pybullet's build banner lines; every other line kept as it was."""
    return "".join(line for line in text.splitlines(keepends=True) if not PYBULLET_BANNER.match(line.rstrip("\n")))
