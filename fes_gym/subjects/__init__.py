"""Subjects as data: shipped parameter sets with provenance, loading, validation, sampling."""

from .registry import SubjectLike, list_subjects, load_subject, load_subject_file, subject_from_mapping
from .sampler import SubjectSampler, held_out_subjects
from .schema import Subject, required_knee_parameters, validate_knee_parameters

__all__ = [
    "Subject", "SubjectLike", "list_subjects", "load_subject", "load_subject_file",
    "required_knee_parameters", "subject_from_mapping", "validate_knee_parameters",
    "SubjectSampler", "held_out_subjects",
]
