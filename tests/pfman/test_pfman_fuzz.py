"""Seeded fuzzing of the front end.

Mutates the corpus (token deletion, duplication, swap, truncation, random
bytes, token splicing between shaders, deep nesting) and requires that every
mutant either checks or yields diagnostics: never an exception, never a hang
(each case must finish within PER_CASE_SECONDS, generous so that slow CI
machines do not flake; this bounds runaway behaviour, not speed).
The number of cases run is printed (run pytest with -s to see it).
"""
import random
import time
from pathlib import Path

import pfman
from pfman.diagnostics import DiagnosticSink
from pfman.lexer import tokenize
from pfman.source import SourceFile

SEED = 19980719
CASES = 2400
PER_CASE_SECONDS = 5.0
CORPUS = sorted((Path(pfman.__file__).parent / "corpus").glob("*.pf"))


def _token_texts(text):
    tokens = tokenize(SourceFile("fuzz", text), DiagnosticSink(max_errors=10 ** 9))
    return [t.text if t.kind != "STRING" else t.text for t in tokens if t.kind != "EOF"]


_TYPE_POOL = ["float", "color", "point", "vector", "normal", "string", "uniform", "varying"]
_KEYWORD_POOL = set(_TYPE_POOL) | {"surface", "light", "if", "else", "while", "for", "return", "illuminance",
                                   "illuminate", "solar", "fixed", "unsigned", "output", "extern", "void",
                                   "break", "continue", "transform_as_point", "transform_as_vector",
                                   "transform_as_normal", "transform_as_texture", "unit"}
_IDENTS = []


def pool_idents(pool):
    if not _IDENTS:
        _IDENTS.extend(t for t in pool if t[:1].isalpha() and t not in _KEYWORD_POOL)
    return _IDENTS


def _mutate(rng, texts, token_lists, pool):
    choice = rng.randrange(11)
    index = rng.randrange(len(texts))
    text = texts[index]
    tokens = list(token_lists[index])
    if choice == 0:        # delete tokens
        for _ in range(rng.randint(1, 4)):
            if tokens:
                del tokens[rng.randrange(len(tokens))]
    elif choice == 1:      # duplicate a run of tokens
        i = rng.randrange(len(tokens))
        tokens[i:i] = tokens[i:i + rng.randint(1, 8)]
    elif choice == 2:      # swap two tokens
        for _ in range(rng.randint(1, 3)):
            i, j = rng.randrange(len(tokens)), rng.randrange(len(tokens))
            tokens[i], tokens[j] = tokens[j], tokens[i]
    elif choice == 3:      # truncate the source text
        return text[:rng.randrange(len(text))]
    elif choice == 4:      # random bytes (decoded permissively) spliced in
        i = rng.randrange(len(text))
        noise = bytes(rng.randrange(256) for _ in range(rng.randint(1, 12))).decode("latin-1")
        return text[:i] + noise + text[i:]
    elif choice == 5:      # replace a token with one from another shader
        for _ in range(rng.randint(1, 4)):
            tokens[rng.randrange(len(tokens))] = rng.choice(pool)
    elif choice == 6:      # deep nesting of parentheses / blocks / unary minus
        depth = rng.choice([300, 1000, 5000])
        kind = rng.randrange(4)
        if kind == 0:
            body = "Ci = " + "(" * depth + "1" + ")" * depth + ";"
        elif kind == 1:
            body = "{" * depth + "Ci = 1;" + "}" * depth
        elif kind == 2:
            body = "Ci = " + "-" * depth + "1;"
        else:
            body = "Ci = 1" + " + s" * depth + ";"
        if rng.random() < 0.5:   # sometimes unbalanced
            body = body[: len(body) // 2]
        return "surface deep() {" + body + "}"
    elif choice == 7:      # insert keywords that change structure
        for _ in range(rng.randint(1, 3)):
            tokens.insert(rng.randrange(len(tokens) + 1), rng.choice(
                ["if", "else", "{", "}", "(", ")", ";", "illuminance", "solar", "fixed", "<", ">",
                 "uniform", "varying", "output", "return", "break", ",", "=", "?", ":", "[", "]"]))
    elif choice in (9, 10):  # same-class replacement: syntax stays valid, the checker is exercised
        numbers = ["0", "1", "-1", "300", "0.1", "1e30", "65536", "2.5"]
        for _ in range(rng.randint(1, 3)):
            i = rng.randrange(len(tokens))
            token = tokens[i]
            if token[:1].isalpha() and token not in _KEYWORD_POOL:
                tokens[i] = rng.choice(pool_idents(pool))
            elif token[:1].isdigit():
                tokens[i] = rng.choice(numbers)
            elif token in _KEYWORD_POOL:
                tokens[i] = rng.choice(_TYPE_POOL) if token in _TYPE_POOL else token
            elif token in "+-*/%.^":
                tokens[i] = rng.choice("+-*/%.^")
    else:                  # splice halves of two different shaders
        other = token_lists[rng.randrange(len(texts))]
        tokens = tokens[: rng.randrange(len(tokens))] + list(other[rng.randrange(len(other)):])
    return " ".join(tokens)


def test_fuzz_front_end_never_crashes():
    rng = random.Random(SEED)
    texts = [p.read_text() for p in CORPUS]
    token_lists = [_token_texts(t) for t in texts]
    pool = sorted({tok for tokens in token_lists for tok in tokens})
    run = 0
    started = time.perf_counter()
    slowest = 0.0
    clean = 0
    checked = 0
    for case in range(CASES):
        source = _mutate(rng, texts, token_lists, pool)
        begin = time.perf_counter()
        try:
            result = pfman.check_source(source, f"fuzz{case}.pf")
            for diagnostic in result.diagnostics:
                diagnostic.render()
            if result.program is not None and not any(d.severity == 'error' and d.message.startswith(('expected', 'unexpected')) for d in result.diagnostics):
                checked += 1
            if result.ok:
                clean += 1
                from pfman.dump import dump_ast
                from pfman.widths import dump_widths
                dump_ast(result.program, annotations=True)
                dump_widths(result.program)
        except Exception as error:  # noqa: BLE001 - the point of the test
            raise AssertionError(f"case {case} raised {error!r} on source:\n{source[:2000]}") from error
        elapsed = time.perf_counter() - begin
        slowest = max(slowest, elapsed)
        assert elapsed < PER_CASE_SECONDS, f"case {case} took {elapsed:.1f}s:\n{source[:500]}"
        run += 1
    total = time.perf_counter() - started
    print(f"\nfuzz: {run} cases in {total:.1f}s, {checked} reached the checker, {clean} checked clean (slowest {slowest * 1000:.0f} ms)")
    assert run >= 2000
