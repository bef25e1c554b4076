"""The fast engine's register words, vectorised, against `word_of` one by one."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from apacc.sim.fast import NonFiniteWord, ZeroWord, value_of, word_of, words_of

register_words = st.one_of(
    st.none(),
    st.integers(0, 2**32 - 1),  # any word, as the engine holds it (value_of)
    st.sampled_from([0, 0x80000000, 0x00000001, 0x807FFFFF, 0x7F800000, 0xFFC00000]),
)


@settings(max_examples=300, deadline=None)
@given(st.lists(register_words, max_size=64))
def test_words_of_is_word_of_of_each_register(words):
    registers = [None if w is None else value_of(w) for w in words]
    assert words_of(registers) == [word_of(v) for v in registers]


def test_zero_words_keep_their_bits_and_minus_zero_is_zero():
    registers = [ZeroWord(5), -0.0, 0.0, None, 1.5, NonFiniteWord(0x7F800000)]
    assert words_of(registers) == [5, 0, 0, None, 0x3FC00000, 0x7F800000]
    assert words_of(registers[:5]) == [5, 0, 0, None, 0x3FC00000]
    assert np.float32(1.5).view(np.uint32) == 0x3FC00000
