#!/usr/bin/python3
"""Checks docker/Dockerfile with what runs here without a Docker engine: every file it copies
exists, every stage installs through scripts/install-deps.sh, and the package lists provide
every shared library the programs need (readelf + dpkg): the server image's list svc-server's,
the runtime image's svc-agent's. (test_compose.py checks compose.yaml; scripts/container-check.sh
builds and runs the images.)"""
import os
import re
import subprocess
import sys
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build")


def read(path):
    with open(os.path.join(ROOT, path)) as f:
        return f.read()


def packages(*lists):
    """The packages of install-deps.sh's named lists."""
    script = "; ".join(f"source <(sed -n '/^{name}=(/,/^)/p' scripts/install-deps.sh)"
                       for name in lists)
    echo = " ".join(f"${{{name}[@]}}" for name in lists)
    out = subprocess.run(["bash", "-c", f"{script}; echo {echo}"], cwd=ROOT,
                         capture_output=True, text=True, check=True)
    return set(out.stdout.split())


class Dockerfile(unittest.TestCase):
    def test_copied_files_exist(self):
        for line in read("docker/Dockerfile").splitlines():
            m = re.match(r"COPY (?!--from)(\S+) ", line)
            if m and m.group(1) != ".":
                self.assertTrue(os.path.exists(os.path.join(ROOT, m.group(1))), line)

    def test_every_stage_installs_with_the_shared_script(self):
        text = read("docker/Dockerfile")
        stages = re.findall(r"^FROM (\S+) AS (\S+)", text, re.M)
        self.assertEqual(stages, [("debian:12", "build"), ("debian:12-slim", "server"),
                                  ("server", "runtime")])
        for group in ("build", "server", "runtime"):
            self.assertIn(f"install-deps.sh {group} ", text)

    def test_the_image_targets_x86_64_v3(self):
        self.assertIn("-DSVC_AGENT_ARCH=x86-64-v3", read("docker/Dockerfile"))

    def test_package_lists_provide_every_needed_library(self):
        base = {"libc6", "libgcc-s1", "libstdc++6"}  # in every Debian image
        server = packages("SERVER_LIBRARIES") | base
        runtime = packages("SERVER_LIBRARIES", "AGENT_LIBRARIES", "PYTHON_PACKAGES") | base
        self.assertFalse({p for p in server if "opencv" in p}, "the server image has OpenCV")
        for program, provided in (("server/daemon/svc-server", server),
                                  ("agent/cli/svc-agent", runtime)):
            path = os.path.join(BUILD, program)
            if not os.path.exists(path):
                self.skipTest(f"{path} is not built")
            dynamic = subprocess.run(["readelf", "-d", path], capture_output=True,
                                     text=True).stdout
            needed = re.findall(r"\(NEEDED\).*\[(.+?)\]", dynamic)
            self.assertIn("libzmq.so.5", needed)
            for lib in needed:
                owners = subprocess.run(["dpkg", "-S", f"*/{lib}"], capture_output=True,
                                        text=True).stdout
                owners_of = {l.split(":")[0] for l in owners.splitlines()}
                self.assertTrue(owners_of & provided,
                                f"{program} needs {lib} from {owners_of}, not in its image's list")


if __name__ == "__main__":
    unittest.main()
