# pre-commit install   (then the hooks run on every commit; `pre-commit run --all-files` runs them once)
# The settings live in pyproject.toml ([tool.ruff], [tool.mypy]); these hooks only run the tools.
repos:
  - repo: https://github.com/astral-sh/ruff-pre-commit
    rev: v0.17.7  # keep in step with the ruff of the dev environment
    hooks:
      - id: ruff
        args: [--fix]
      - id: ruff-format
  - repo: local
    hooks:
      # mypy from the project's own environment, so that numpy, pydantic (and its plugin) are seen
      - id: mypy
        name: mypy (model, kinematics)
        entry: mypy
        language: system
        types: [python]
        files: ^src/kinematica/(model|kinematics)/
        pass_filenames: false  # the checked files are [tool.mypy] files in pyproject.toml
