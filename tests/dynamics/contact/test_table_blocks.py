"""The contact table built in blocks of poses is the table built at once."""

import numpy as np

import dynamics.contact.geometry as geometry
from dynamics.contact.profiles import load_profile
from tests.shipped import CONFIG, REPOSITORY


def test_table_in_blocks_is_the_table_at_once(monkeypatch):
    wheel = load_profile(REPOSITORY / CONFIG["profiles"]["wheel"])
    rail = load_profile(REPOSITORY / CONFIG["profiles"]["rail"])
    eta0, r0 = -0.0105, 0.46  # the centred wheel of the shipped sets (rolling circle - rail origin) [m]

    def table(block):
        monkeypatch.setattr(geometry, "TABLE_BLOCK_POSES", block)
        return geometry.ContactTable.build(
            wheel,
            rail,
            nominal_radius=r0,
            lateral_range=(eta0 - 0.008, eta0 + 0.008),
            roll_range=(-0.01, 0.01),
            n_lateral=41,
            n_roll=5,
        )

    at_once, blocks = table(10**6), table(12)  # blocks of 2 lateral positions, the last of 1
    np.testing.assert_array_equal(blocks.values, at_once.values)
