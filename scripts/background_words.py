"""Write assistant/speech/data/background_words.txt: everyday English words, most frequent first.

    .venv/bin/python scripts/background_words.py [--count 2000]

The PocketSphinx recognizer puts these words beside its phrases, so that speech that is not a
command ("four queen of clubs", "he was not an ill disposed young man") can be explained as
ordinary words rather than forced onto the nearest command (``background_words`` and
``garbage_fsg`` in ``assistant/speech/pocketsphinx.py``). The frequencies are the unigram
probabilities of the English language model inside the pocketsphinx wheel (``en-us.lm.bin``),
over the words of its pronouncing dictionary: no download, and the same list on every machine
with the same wheel.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
OUT = REPO / "assistant" / "speech" / "data" / "background_words.txt"
_WORD = re.compile(r"^[a-z]+(?:'[a-z]+)?$")


def frequent_words(count: int) -> list[str]:
    """The ``count`` most probable unigrams of the wheel's LM that the dictionary can say."""
    import pocketsphinx

    model = Path(pocketsphinx.get_model_path()) / "en-us"
    lm = pocketsphinx.NGramModel.readfile(str(model / "en-us.lm.bin"))
    words = set()
    for line in (model / "cmudict-en-us.dict").read_text().splitlines():
        word = line.split(" ", 1)[0]
        if _WORD.match(word):
            words.add(word)
    unknown = lm.prob(["zzzzqqq"])  # the score of a word outside the LM
    scored = [(lm.prob([w]), w) for w in words]
    ranked = sorted(((s, w) for s, w in scored if s > unknown), key=lambda sw: (-sw[0], sw[1]))
    return [w for _, w in ranked[:count]]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--count", type=int, default=2000)
    args = ap.parse_args(argv)
    words = frequent_words(args.count)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(
        "# Everyday English words, most frequent first: scripts/background_words.py made this\n"
        "# from the pocketsphinx wheel's en-us.lm.bin unigrams. One word per line.\n"
        + "\n".join(words)
        + "\n"
    )
    print(f"wrote {len(words)} words to {OUT.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
