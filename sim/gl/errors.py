"""``GLError``: a bad API call, raised at once (not OpenGL's glGetError flag).

The message names the call and the bad argument and says what was expected;
``.call`` and ``.argument`` hold them.  The call has no effect: the state and
what was drawn before it are kept.
"""
from __future__ import annotations


class GLError(ValueError):
    def __init__(self, call: str, argument, message: str):
        self.call, self.argument = call, argument
        super().__init__(f"{call}: {argument!r} {message}" if argument is not None
                         else f"{call}: {message}")
