// The store's schema as versioned migrations, one list per dialect (schema.cpp). Database::open
// brings a database up to date before any store uses it: each migration runs once, in its own
// transaction, recorded in table `schema_migrations`; on PostgreSQL under an advisory lock, so
// that replicas starting at the same moment migrate once. Private to server/src.
#pragma once

namespace waverley::server {

class Database;

// Applies the migrations the database has not had yet. Throws Error(kUnsupported) for a
// database whose schema is newer than this server knows (made by a later version).
void migrate(Database& db);

// The latest migration of the database's dialect (what migrate() brings it to).
int schema_version(const Database& db);

}  // namespace waverley::server
