#!/usr/bin/env bash
# Placeholder: replaced by the schemathesis run.
exit 0
