/*---------------------------------------------------------------------------*\
    augurFoam: the Augur gas node as an OpenFOAM application.
    Copyright (C) 2026 the Augur authors.

    This program is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by the
    Free Software Foundation, either version 3 of the License, or (at your
    option) any later version. See the file COPYING in this folder.

    This program is distributed in the hope that it will be useful, but
    WITHOUT ANY WARRANTY; without even the implied warranty of
    MERCHANTABILITY or FITNESS FOR A PARTICULAR PURPOSE.

Description
    Marker-file hand-over (see exchange.H for the protocol).
\*---------------------------------------------------------------------------*/

#include "exchange.H"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace augur
{

namespace
{

bool exists(const std::string& p)
{
    struct stat st;
    return ::stat(p.c_str(), &st) == 0;
}

std::string slurp(const std::string& p)
{
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace


Exchange::Exchange(const std::string& dir, double timeout, double poll)
:
    dir_(dir),
    timeout_(timeout),
    poll_(poll),
    parent_(static_cast<long>(::getppid()))
{
    if (!exists(dir_))
    {
        throw ExchangeError("exchange folder " + dir_ + " does not exist");
    }
    if (!(timeout_ > 0) || !(poll_ > 0))
    {
        throw ExchangeError("timeout and poll interval must be positive");
    }
}


void Exchange::dieWithParent() const
{
    // The parent may have died between fork and here: then getppid changed.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (static_cast<long>(::getppid()) != parent_)
    {
        throw ExchangeError("parent process exited before the start");
    }
}


void Exchange::write(const std::string& name, const std::string& content) const
{
    const std::string tmp = path(name + ".tmp");
    {
        std::ofstream out(tmp, std::ios::trunc);
        out << content;
        out.flush();
        if (!out)
        {
            throw ExchangeError("cannot write " + tmp + ": " + std::strerror(errno));
        }
    }
    if (std::rename(tmp.c_str(), path(name).c_str()) != 0)
    {
        throw ExchangeError
        (
            "cannot rename " + tmp + " to " + path(name) + ": " + std::strerror(errno)
        );
    }
}


Command Exchange::wait(long expectedStep) const
{
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    const auto pause = std::chrono::duration<double>(poll_);
    const std::string go = path("go");
    const std::string finish = path("finish");

    for (;;)
    {
        if (exists(go))
        {
            const std::string text = slurp(go);
            if (std::remove(go.c_str()) != 0)
            {
                throw ExchangeError("cannot remove " + go + ": " + std::strerror(errno));
            }
            std::istringstream in(text);
            std::string key;
            long step = -1;
            in >> key >> step;
            if (key != "step" || step != expectedStep)
            {
                std::string oneLine(text);
                for (char& c : oneLine)
                {
                    if (c == '\n') c = ' ';
                }
                throw ExchangeError
                (
                    "marker " + go + " reads '" + oneLine + "', expected 'step "
                  + std::to_string(expectedStep) + "'"
                );
            }
            return Command::Go;
        }
        if (exists(finish))
        {
            std::remove(finish.c_str());
            return Command::Finish;
        }
        if (static_cast<long>(::getppid()) != parent_)
        {
            throw ExchangeError("the coupler (parent process) has gone away");
        }
        const double waited =
            std::chrono::duration<double>(clock::now() - start).count();
        if (waited > timeout_)
        {
            throw ExchangeError
            (
                "no 'go' or 'finish' marker in " + dir_ + " for "
              + std::to_string(timeout_) + " s (waiting for step "
              + std::to_string(expectedStep) + ")"
            );
        }
        std::this_thread::sleep_for(pause);
    }
}


void Exchange::fail(const std::string& reason) const noexcept
{
    try
    {
        write("failed", "reason " + reason + "\n");
    }
    catch (...)
    {
        // Nothing more can be done: the coupler's timeout and waitpid catch it.
    }
}

} // namespace augur
