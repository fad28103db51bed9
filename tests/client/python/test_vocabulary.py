"""The metrics and cell kinds the client reads from svc.proto's descriptors are the world's (docs/world.md)."""

from __future__ import annotations

import unittest

import numpy as np

import svc_client
from svc_client._proto import pb

from svc_testing import SPEC_INFO_KEYS


class VocabularyTest(unittest.TestCase):
    def test_metrics_are_spec_names_of_the_infos_fields_in_order(self) -> None:
        self.assertEqual(set(svc_client.INFO_KEYS), SPEC_INFO_KEYS)
        fields = [f.name for f in pb.Infos.DESCRIPTOR.fields]
        self.assertEqual([m.field for m in svc_client.METRICS], fields)
        by_name = {m.name: m for m in svc_client.METRICS}
        self.assertEqual(by_name["return"].field, "episode_return")
        self.assertEqual(by_name["cleaned"].dtype, np.uint32)
        self.assertEqual(by_name["dirt_cleaned"].dtype, np.float64)

    def test_cell_kinds_carry_spec_colours_and_their_luma(self) -> None:
        kinds = {k.name: k for k in svc_client.CELL_KINDS}
        self.assertEqual([k.number for k in svc_client.CELL_KINDS], list(range(6)))
        self.assertEqual(kinds["WALL"].rgb, (0, 0, 0))
        self.assertEqual(kinds["HEAVY_DIRT"].rgb, (0, 0, 255))
        self.assertEqual(kinds["DIRT"].rgb, (0, 255, 0))
        self.assertEqual(kinds["CLEAN"].rgb, (255, 255, 255))
        self.assertEqual(kinds["VISITED"].rgb, (255, 255, 0))
        self.assertEqual(kinds["ROBOT"].rgb, (255, 0, 0))
        for kind in svc_client.CELL_KINDS:
            r, g, b = kind.rgb
            self.assertEqual(kind.gray, round(0.299 * r + 0.587 * g + 0.114 * b), kind.name)
            self.assertEqual(kind.number, pb.Cell.Value("CELL_" + kind.name))

    def test_actions_are_the_four_moves_then_stop_with_their_offsets(self) -> None:
        # docs/world.md, Actions: row 0 is the top of the map.
        self.assertEqual([(a.name, a.number, a.row_offset, a.col_offset)
                          for a in svc_client.ACTIONS],
                         [("UP", 0, -1, 0), ("LEFT", 1, 0, -1), ("RIGHT", 2, 0, 1),
                          ("DOWN", 3, 1, 0), ("STOP", 4, 0, 0)])
        self.assertEqual((svc_client.UP, svc_client.LEFT, svc_client.RIGHT, svc_client.DOWN,
                          svc_client.STOP), (0, 1, 2, 3, 4))

    def test_memory_planes_are_six_a_level_two_summaries_and_ten_compass_planes(self) -> None:
        self.assertEqual(svc_client.memory_planes(4), 26)
        self.assertEqual(svc_client.memory_planes(4, compass=True), 36)
        self.assertEqual(svc_client.memory_planes(1), 8)

    def test_memory_kinds_are_unknown_then_the_stored_cell_kinds(self) -> None:
        self.assertEqual(svc_client.MEMORY_KINDS,
                         ("UNKNOWN", "WALL", "HEAVY_DIRT", "DIRT", "CLEAN", "VISITED"))
        for number, name in enumerate(svc_client.MEMORY_KINDS[1:]):
            self.assertEqual(svc_client.CELL_KINDS[number].name, name)


if __name__ == "__main__":
    unittest.main()
