"""Skips, with the reason, when the suite or the rodchain binary is missing."""

import pytest


def _binary():
    try:
        from rodchain_cosseratbench.binary import BinaryNotFound, find_binary
    except ImportError as error:  # cosseratbench or numpy missing
        pytest.skip(f"rodchain_cosseratbench not importable: {error}")
    try:
        return find_binary()
    except BinaryNotFound as error:
        pytest.skip(str(error))


@pytest.fixture
def rodchain():
    """The rodchain binary, or a skip saying how to build it."""
    pytest.importorskip("cosseratbench", reason="cosseratbench is not installed")
    return _binary()
