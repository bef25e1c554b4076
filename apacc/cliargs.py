"""argparse value types the commands share: each parses one option value or says why not
(argparse turns the message into a usage error, exit code 2)."""

from __future__ import annotations

import argparse


def whole_number(minimum: int):
    """A type for integers >= `minimum` (decimal or 0x hex)."""

    def parse(text: str) -> int:
        try:
            value = int(text, 0)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected a number >= {minimum}, got {value}")
        return value

    return parse


def finite_number(what: str, positive: bool):
    """A type for finite floats that are > 0 (`positive`) or >= 0; `what` names the value."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if not (value > 0 if positive else value >= 0) or value == float("inf"):
            raise argparse.ArgumentTypeError(
                f"expected {what} {'> 0' if positive else '>= 0'}, got {text}")
        return value

    return parse
