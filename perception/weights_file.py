"""Weights files checked before anything reads them: the model card's sha256, and the archive's CRCs.

``torch.load`` does not check the CRC-32 that a ``.pt`` archive (a zip) records for each entry, so a
file with flipped bytes loads as different numbers. ``verify_weights`` reads every entry of the
archive (a stored CRC that does not match refuses the file) and, where the model card beside the
weights records their ``weights_sha256``, compares the file's hash with it: the weights flown are the
ones the card describes. Used by every loader of weights (policies, detectors), so it sits in the
lowest layer.
"""

from __future__ import annotations

import hashlib
import zipfile
from pathlib import Path

CHUNK = 1 << 20
CARD_KEY = "weights_sha256"  # the model card's record of its weights' content


class CorruptWeightsError(ValueError):
    """A weights file whose content is not what its archive or its model card records."""

    def __init__(self, message: str, path: Path) -> None:
        super().__init__(message)
        self.path = path

    def __reduce__(self) -> tuple[type[CorruptWeightsError], tuple[str, Path]]:
        """Rebuilt from ``__init__``'s arguments (not ``args``, which lack the path), so that it
        unpickles where a worker process sends it."""
        return type(self), (self.args[0], self.path)


def sha256_file(path: Path) -> str:
    """The hex sha256 of a file's bytes."""
    digest = hashlib.sha256()
    with Path(path).open("rb") as f:
        while chunk := f.read(CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


def check_archive(path: Path, what: str, error: type[CorruptWeightsError] = CorruptWeightsError) -> None:
    """Read every entry of the zip archive ``path`` (a ``.pt`` or an SB3 ``.zip``), which checks each
    against the CRC-32 it was written with; a file that is no zip archive is left to its reader."""
    if not zipfile.is_zipfile(path):
        return
    try:
        with zipfile.ZipFile(path) as archive:
            bad = archive.testzip()
    except (zipfile.BadZipFile, OSError, EOFError, ValueError, NotImplementedError) as exc:
        raise error(f"{what} {path} is corrupt: its archive is unreadable ({type(exc).__name__}: {exc})",
                    path) from None
    if bad is not None:
        raise error(f"{what} {path} is corrupt: its archive entry {bad!r} fails its CRC check "
                    f"(bytes changed since it was written)", path)


def card_digest(card: object, where: str, error: type[Exception]) -> str | None:
    """The ``weights_sha256`` that the model card's JSON object ``card`` records, None where it records
    none; anything but 64 hex digits raises ``error`` naming ``where``, the card."""
    digest = card.get(CARD_KEY) if isinstance(card, dict) else None
    if digest is not None and not (isinstance(digest, str) and len(digest) == 64
                                   and all(c in "0123456789abcdef" for c in digest.lower())):
        raise error(f"{where}: {CARD_KEY}={digest!r} is invalid: allowed 64 hex digits")
    return digest


def check_sha256(path: Path, expected_sha256: str | None, what: str, card: Path | None = None,
                 error: type[CorruptWeightsError] = CorruptWeightsError) -> None:
    """Refuse ``path`` unless its sha256 is ``expected_sha256`` (the card's record; None: no check)."""
    if expected_sha256 is None:
        return
    actual = sha256_file(path)
    if actual != expected_sha256.lower():
        where = f" in {card}" if card is not None else ""
        raise error(f"{what} {path} is corrupt or not the one its model card describes: sha256 "
                    f"{actual[:16]}..., the card{where} records {expected_sha256[:16]}...", path)


def verify_weights(path: Path, expected_sha256: str | None, what: str, card: Path | None = None,
                   error: type[CorruptWeightsError] = CorruptWeightsError) -> None:
    """Refuse ``path`` unless its archive's CRCs hold and, when ``expected_sha256`` is given (the
    card's record), its sha256 is that one. ``what`` names the kind of file in the message."""
    check_sha256(path, expected_sha256, what, card, error)
    check_archive(path, what, error)
