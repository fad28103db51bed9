"""The metrics and cell kinds the client reads from svc.proto's descriptors are SPEC.md's."""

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

    def test_memory_kinds_are_unknown_then_the_stored_cell_kinds(self) -> None:
        self.assertEqual(svc_client.MEMORY_KINDS,
                         ("UNKNOWN", "WALL", "HEAVY_DIRT", "DIRT", "CLEAN", "VISITED"))
        for number, name in enumerate(svc_client.MEMORY_KINDS[1:]):
            self.assertEqual(svc_client.CELL_KINDS[number].name, name)


if __name__ == "__main__":
    unittest.main()
