"""The project's error-against-run-time report (scripts/report.py; docs/report.md).

- ``post.scenes``: finds the scenes under cases/ and loads what each provides (its
  ``report.py`` module or its ``report.csv``) into one schema.
- ``post.curve``: where a coupled point lies against the stock error-versus-time curve
  (Python stdlib only, so the tests can import it without the virtual environment).
- ``post.plot``: the log-log error-versus-wall-time plot (matplotlib).
- ``post.render``: the side-by-side vorticity pictures (pyvista, off-screen).
- ``post.markdown``: the scene's section of REPORT.md.
"""
