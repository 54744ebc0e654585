"""Builders and fixtures shared by the tests (no test module imports another).

- ``runs``: hand-built runs (``hand_run``, ``run_meta``, ``frames_table``, ``sighting``,
  ``sightings_table``, ``world_doc``); every hand-laid run of the tests is made with them.
- ``figures``: the ``drawn`` fixture (the figures a report saves) and readers of what a
  figure draws (legend entries, tick labels, texts, marker points, bar spans).
- ``ingest``, ``replay``, ``report``, ``scene``, ``sim``, ``simdata``, ``bags``,
  ``processes``: the inputs of one test folder each; conftests re-export their fixtures.
"""
