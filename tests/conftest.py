"""The test suite's root: pytest puts this folder on sys.path, so shared test harnesses
(golden.py) import by name from every test folder."""
