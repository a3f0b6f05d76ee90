"""What one chapter of the book needs and no other: one module per chapter, named after it
(``support.noise_and_update_rate`` for ``04_noise_and_update_rate.py``).

The chapters run with ``book/`` as their working directory and import ``support.<name>``; the
chapter tests import the same modules (``tests/conftest.py`` puts ``book/`` on ``sys.path``).
What more than one chapter needs lives in ``ladar_core`` and is tested there.
"""
