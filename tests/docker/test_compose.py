#!/usr/bin/python3
"""docker/compose.yaml as compose would read it, checked against the programs that exist.

No Docker engine runs here, so the file is checked for what compose would do with it: it
parses; every service's image is built from a Dockerfile stage that exists; every command
names a program of the build and only flags that program's ``--help`` lists; the agent
connects to the port the server binds and exposes; the server's metrics are on its container
address, on a port it exposes; and the scale-out example (in this file's
header and in the README) connects to exactly the replicas ``--scale server=N`` starts, under
the names compose gives them (``<project>-<service>-<n>``, the project being the folder of
the compose file unless the file sets ``name``).

Usage: test_compose.py BUILD_DIR
"""
import os
import re
import shlex
import subprocess
import sys
import unittest

import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BUILD = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build")
COMPOSE = os.path.join(ROOT, "docker", "compose.yaml")
# The programs an image holds, as built in the build tree.
PROGRAMS = {
    "svc-server": os.path.join(BUILD, "server", "daemon", "svc-server"),
    "svc-agent": os.path.join(BUILD, "agent", "cli", "svc-agent"),
}
SUBCOMMANDS = {"svc-agent": {"train", "eval", "list"}, "svc-server": {"keygen"}}


def load_compose():
    with open(COMPOSE, encoding="utf-8") as f:
        return yaml.safe_load(f)


# The one shell construct the commands use, kept as one word when `sh -c` is split.
HOSTNAME_I = "$(hostname -i)"


def command_words(command):
    """A service's command as argv, with compose's `$$` unescaped and `sh -c "exec ..."` opened."""
    argv = shlex.split(command) if isinstance(command, str) else [str(w) for w in command]
    argv = [w.replace("$$", "$") for w in argv]
    if argv[:2] == ["sh", "-c"]:
        argv = [w.replace("HOSTNAME_I", HOSTNAME_I)
                for w in shlex.split(argv[2].replace(HOSTNAME_I, "HOSTNAME_I"))]
        if argv[0] == "exec":
            argv = argv[1:]
    return argv


def help_text(program, subcommand):
    args = [PROGRAMS[program]] + ([subcommand] if subcommand else []) + ["--help"]
    result = subprocess.run(args, capture_output=True, text=True, timeout=30)
    return result.stdout + result.stderr


def flags_of(argv):
    return [w.split("=", 1)[0] for w in argv if w.startswith("--")]


def scale_examples(text):
    """(replicas, [connect endpoints]) of each `up --scale server=N` + `run agent` example."""
    joined = re.sub(r"\\\n\s*#?\s*", " ", text)  # shell continuation lines, also in comments
    examples = []
    for m in re.finditer(r"--scale server=(\d+).*?\n.*?run agent (svc-agent[^\n]*)", joined):
        examples.append((int(m.group(1)), re.findall(r"--connect (\S+)", m.group(2)),
                         m.group(2)))
    return examples


class ComposeFile(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.compose = load_compose()
        cls.services = cls.compose["services"]
        missing = [p for p, path in PROGRAMS.items() if not os.path.exists(path)]
        if missing:
            raise unittest.SkipTest(f"{', '.join(missing)} not built in {BUILD}")

    def server_port(self):
        argv = command_words(self.services["server"]["command"])
        bind = argv[argv.index("--bind") + 1]
        m = re.fullmatch(r"tcp://\$\(hostname -i\):(\d+)", bind)
        self.assertIsNotNone(m, f"the server binds {bind!r}, not its container address")
        return m.group(1)

    def test_parses_with_a_server_and_an_agent(self):
        self.assertEqual(set(self.services), {"server", "agent"})

    def test_images_are_built_from_stages_of_the_dockerfile(self):
        with open(os.path.join(ROOT, "docker", "Dockerfile"), encoding="utf-8") as f:
            stages = set(re.findall(r"^FROM \S+ AS (\S+)", f.read(), re.M))
        images = {}
        for name, service in self.services.items():
            build = service["build"]
            self.assertEqual(os.path.normpath(os.path.join(ROOT, "docker", build["context"])), ROOT)
            self.assertTrue(os.path.exists(os.path.join(ROOT, build["dockerfile"])), name)
            self.assertIn(build["target"], stages, f"{name}: no stage {build['target']}")
            images[service["image"]] = build["target"]
        self.assertEqual(images, {"svc-server:latest": "server", "svc:latest": "runtime"})

    def test_commands_name_programs_and_flags_that_exist(self):
        for name, service in self.services.items():
            argv = command_words(service["command"])
            program = argv[0]
            self.assertIn(program, PROGRAMS, f"{name} runs {program}, not a program of svc")
            sub = argv[1] if len(argv) > 1 and argv[1] in SUBCOMMANDS[program] else None
            text = help_text(program, sub)
            for flag in flags_of(argv):
                self.assertRegex(text, rf"(^|[\s,]){re.escape(flag)}\b",
                                 f"{name}: {program} {sub or ''} has no {flag}")

    def test_the_agent_reaches_the_port_the_server_binds_and_exposes(self):
        port = self.server_port()
        self.assertIn(port, [str(p) for p in self.services["server"]["expose"]])
        argv = command_words(self.services["agent"]["command"])
        self.assertEqual(argv[argv.index("--connect") + 1], f"tcp://server:{port}")
        self.assertIn("server", self.services["agent"]["depends_on"])

    def test_metrics_are_served_on_the_container_address_and_exposed(self):
        argv = command_words(self.services["server"]["command"])
        self.assertIn("--metrics", argv, "the server serves no metrics")
        m = re.fullmatch(r"\$\(hostname -i\):(\d+)", argv[argv.index("--metrics") + 1])
        self.assertIsNotNone(m, "the metrics are not bound to the container address")
        self.assertIn(m.group(1), [str(p) for p in self.services["server"]["expose"]])
        self.assertNotEqual(m.group(1), self.server_port())

    def test_scale_out_examples_use_the_endpoints_compose_gives(self):
        project = self.compose.get("name") or os.path.basename(os.path.dirname(COMPOSE))
        port = self.server_port()
        with open(COMPOSE, encoding="utf-8") as f:
            header = f.read()
        with open(os.path.join(ROOT, "README.md"), encoding="utf-8") as f:
            readme = f.read()
        for where, text in (("compose.yaml", header), ("README.md", readme)):
            examples = scale_examples(text)
            self.assertTrue(examples, f"{where} has no scale-out example")
            for replicas, endpoints, command in examples:
                wanted = [f"tcp://{project}-server-{i}:{port}" for i in range(1, replicas + 1)]
                self.assertEqual(endpoints, wanted, where)
                text_of_help = help_text("svc-agent", "train")
                for flag in flags_of(shlex.split(command)):
                    self.assertIn(flag, text_of_help, f"{where}: svc-agent train has no {flag}")


if __name__ == "__main__":
    unittest.main()
