// Output folders: created with their parents, or an InputError naming the
// folder and what it is for (a file in the way, no permission, an empty path).
#pragma once

#include <string>

namespace ellitrack {

// Creates `path` (and its parents) unless it is already a folder. Throws
// InputError "<path>: <field>: cannot create the folder: <reason>" (`field`
// says what the folder is, e.g. "--out" or "output folder"); an empty path
// is refused the same way.
void CreateFolder(const std::string& path, const std::string& field);

// Checks, before any work is done, that the folder which would hold the
// output file `path` exists (a relative name without a folder: the current
// one): throws InputError "<path>: <field>: its folder F does not exist".
void RequireParentFolder(const std::string& path, const std::string& field);

// Refuses an output folder that holds another command's results, before
// anything is written there: throws InputError "<path>/<name>: <field>:
// <why>" when `path`/`name` exists (e.g. synth's truth.csv in a folder given
// to `track --out`, whose joints.csv would replace the truth's).
void RefuseIfPresent(const std::string& path, const std::string& name, const std::string& field, const std::string& why);

}  // namespace ellitrack
