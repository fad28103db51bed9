#!/usr/bin/python3
"""Checks docker/ with what runs here without a Docker engine: every file the Dockerfile
copies exists, both stages install through scripts/install-deps.sh, the runtime package list
provides every shared library the installed programs need (readelf + dpkg), and the compose
file's services use the image and flags that exist."""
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


def runtime_packages():
    out = subprocess.run(["bash", "-c", "source <(sed -n '/^RUNTIME_LIBRARIES=(/,/^)/p;"
                          "/^PYTHON_PACKAGES=(/,/^)/p' scripts/install-deps.sh); "
                          "echo ${RUNTIME_LIBRARIES[@]} ${PYTHON_PACKAGES[@]}"],
                         cwd=ROOT, capture_output=True, text=True, check=True)
    return set(out.stdout.split())


class Dockerfile(unittest.TestCase):
    def test_copied_files_exist(self):
        for line in read("docker/Dockerfile").splitlines():
            m = re.match(r"COPY (?!--from)(\S+) ", line)
            if m and m.group(1) != ".":
                self.assertTrue(os.path.exists(os.path.join(ROOT, m.group(1))), line)

    def test_both_stages_install_with_the_shared_script(self):
        text = read("docker/Dockerfile")
        self.assertIn("install-deps.sh build", text)
        self.assertIn("install-deps.sh runtime", text)
        self.assertEqual(len(re.findall(r"^FROM ", text, re.M)), 2)

    def test_runtime_packages_provide_every_needed_library(self):
        base = {"libc6", "libgcc-s1", "libstdc++6"}  # in every Debian image
        provided = runtime_packages() | base
        for program in ("server/daemon/svc-server", "agent/cli/svc-agent"):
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
                packages = {l.split(":")[0] for l in owners.splitlines()}
                self.assertTrue(packages & provided,
                                f"{program} needs {lib} from {packages}, not in the runtime list")

    def test_compose_services(self):
        text = read("docker/compose.yaml")
        self.assertIn("--bind tcp://$$(hostname -i):5555", text)
        self.assertIn("tcp://server:5555", text)
        self.assertIn("image: svc:latest", text)


if __name__ == "__main__":
    unittest.main()
