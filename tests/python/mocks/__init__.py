"""Test doubles of the two FMUs (README.md): the committed interfaces around models in C."""

from .build import build_mock_fmus, interface_header, mock_model_description

__all__ = ["build_mock_fmus", "interface_header", "mock_model_description"]
