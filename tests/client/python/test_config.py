"""Keyword configuration -> EnvConfig, checked on the client before anything is sent."""

from __future__ import annotations

import os
import tempfile
import unittest

from svc_client import InvalidArgumentError, config_fields
from svc_client._proto import pb
from svc_client.config import make_config


class MakeConfigTest(unittest.TestCase):
    def test_names_and_values_map_onto_the_message(self) -> None:
        config = make_config("SvcEnv", dict(height=12, width=16, max_steps=200,
                                             generator="rooms", collision="BUMP",
                                             observation="OBSERVATION_MODE_CELLS",
                                             reward_dirt=2, cell_px=None))
        self.assertEqual((config.height, config.width, config.max_steps), (12, 16, 200))
        self.assertEqual(config.generator, pb.GENERATOR_ROOMS)
        self.assertEqual(config.collision, pb.COLLISION_BUMP)
        self.assertEqual(config.observation, pb.OBSERVATION_MODE_CELLS)
        self.assertEqual(config.reward_dirt, 2.0)
        self.assertFalse(config.HasField("cell_px"), "None means the server's default")
        self.assertFalse(config.HasField("frames"))

    def test_every_proto_field_is_accepted(self) -> None:
        names = {f.name for f in pb.EnvConfig.DESCRIPTOR.fields}
        self.assertEqual(names | {"map_file"}, set(config_fields()))

    def test_map_file_is_read_and_selects_the_file_generator(self) -> None:
        text = b"########\n#R.d...#\n#......#\n#......#\n#......#\n#......#\n#......#\n########\n"
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "map.txt")
            with open(path, "wb") as f:
                f.write(text)
            config = make_config("SvcEnv", dict(map_file=path))
        self.assertEqual(config.map_data, text)
        self.assertEqual(config.generator, pb.GENERATOR_FILE)

    def test_missing_map_file_names_the_field(self) -> None:
        with self.assertRaises(InvalidArgumentError) as caught:
            make_config("SvcEnv", dict(map_file="/nonexistent/map.png"))
        self.assertEqual(caught.exception.field, "config.map_data")
        self.assertIn("/nonexistent/map.png", str(caught.exception))

    def test_values_that_cannot_be_encoded_name_the_field(self) -> None:
        for options, field in ((dict(height=-1), "config.height"),
                               (dict(height=2**32), "config.height"),
                               (dict(width=7.5), "config.width"),
                               (dict(frames=True), "config.frames"),
                               (dict(reward_clean="much"), "config.reward_clean"),
                               (dict(collision="wrap"), "config.collision"),
                               (dict(map_data=12), "config.map_data")):
            with self.subTest(options=options):
                with self.assertRaises(InvalidArgumentError) as caught:
                    make_config("SvcEnv", options)
                self.assertEqual(caught.exception.field, field)

    def test_unknown_name_is_a_type_error_with_a_suggestion(self) -> None:
        with self.assertRaises(TypeError) as caught:
            make_config("SvcEnv", dict(max_step=10))
        self.assertIn("'max_step'", str(caught.exception))
        self.assertIn("did you mean 'max_steps'", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
