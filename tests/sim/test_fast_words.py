"""The fast engine's register words, vectorised, against `word_of` one by one."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from apacc.sim.fast import NonFiniteWord, ZeroWord, stream_values, value_of, word_of, words_of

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


@settings(max_examples=100, deadline=None)
@given(st.lists(st.one_of(st.integers(0, 2**32 - 1), register_words.filter(bool)), max_size=150))
def test_stream_values_is_value_of_of_each_word_short_or_long(words):
    values = stream_values(words)
    expected = [value_of(w) for w in words]
    assert [type(v) for v in values] == [type(v) for v in expected]
    assert [word_of(v) for v in values] == words


def test_stream_values_of_a_long_stream_keep_special_words():
    words = [0x3FC00000, 0x80000000, 0x7F800000, 0, 0x00000001] * 20  # 100 words: numpy path
    values = stream_values(words)
    assert [type(v) for v in values[:5]] == [float, ZeroWord, NonFiniteWord, float, ZeroWord]
    assert values[0] == 1.5 and values[3] == 0.0
    assert [word_of(v) for v in values] == words
