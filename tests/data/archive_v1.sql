-- An archive as matfit wrote it at schema version 1 (archive/schema.c's
-- schema_v1, before the operator, the status and the warnings): the
-- migration test opens it and expects its lots, whole, at the current
-- version.  Two lots of CPLA; the second's parameter file carries a warning.
CREATE TABLE mf_meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
INSERT INTO mf_meta VALUES ('schema_version', '1');
CREATE TABLE mf_lot (id TEXT PRIMARY KEY, lot TEXT NOT NULL, material TEXT NOT NULL, tested TEXT NOT NULL, seq BIGINT NOT NULL, added_at TEXT NOT NULL, matfit_version TEXT NOT NULL, source TEXT, params TEXT NOT NULL, summary TEXT);
CREATE TABLE mf_quantity (lot_id TEXT NOT NULL REFERENCES mf_lot(id), name TEXT NOT NULL, unit TEXT, is_function BIGINT NOT NULL, value DOUBLE PRECISION, stderr DOUBLE PRECISION, function TEXT, PRIMARY KEY (lot_id, name));
CREATE TABLE mf_input (lot_id TEXT NOT NULL REFERENCES mf_lot(id), path TEXT NOT NULL, sha256 TEXT NOT NULL, nrows BIGINT, PRIMARY KEY (lot_id, sha256, path));
INSERT INTO mf_lot VALUES ('1111111111111111111111111111111111111111111111111111111111111111', 'old-a', 'CPLA', '2025-03-01', 1, '2025-03-02T10:00:00Z', '0.0.9', 'old-a/', '{"schema": "matfit.params", "schema_version": 1, "material": "CPLA", "batch": "old-a", "matfit_version": "0.0.9", "created": "2025-03-01T10:00:00Z", "quantities": {"tg_dsc": {"description": "glass transition (DSC midpoint)", "value": 57.1, "unit": "degC", "stderr": 0.05, "method": "ASTM E1356", "provenance": {"files": [], "settings": {}, "matfit_version": "0.0.9", "time": "2025-03-01T10:00:00Z"}}}}', NULL);
INSERT INTO mf_quantity VALUES ('1111111111111111111111111111111111111111111111111111111111111111', 'tg_dsc', 'degC', 0, 57.1, 0.05, NULL);
INSERT INTO mf_lot VALUES ('2222222222222222222222222222222222222222222222222222222222222222', 'old-b', 'CPLA', '2025-04-01', 2, '2025-04-02T10:00:00Z', '0.0.9', 'old-b/', '{"schema": "matfit.params", "schema_version": 1, "material": "CPLA", "batch": "old-b", "matfit_version": "0.0.9", "created": "2025-04-01T10:00:00Z", "quantities": {"tg_dsc": {"description": "glass transition (DSC midpoint)", "value": 56.9, "unit": "degC", "stderr": 0.05, "method": "ASTM E1356", "provenance": {"files": [], "settings": {}, "matfit_version": "0.0.9", "time": "2025-04-01T10:00:00Z"}, "warnings": [{"severity": "warning", "message": "a lag the scan rate explains"}]}}}', NULL);
INSERT INTO mf_quantity VALUES ('2222222222222222222222222222222222222222222222222222222222222222', 'tg_dsc', 'degC', 0, 56.9, 0.05, NULL);
